"""Speed of every shipped scenario against the limit of its plant, and the per-step cost of
the platform's on-board components.

For each scenario: simulated time, the CPU time of ``simulate`` (build, run, metrics), the
loop's real-time factor (``Simulator.AdvanceTo`` alone, median of the rounds) and the share of
the time spent in Python (profiled with cProfile: everything outside the C++ of
``Simulator.AdvanceTo`` itself). For platform scenarios, advanced in turn with the loop, a
chunk of simulated time each, round after round in this process: the bare plant (the
MultibodyPlant alone, integrated as the scenario integrates it) and the station (plant,
actuators, sensors) fed fixed commands; their real-time factors and the loop / bare plant and
station / bare plant ratios are medians over the rounds, each ratio taken within its round
(this machine's speed drifts by tens of percent within minutes: a ratio is only taken between
runs a fraction of a second apart). Then the median cost of one call of each on-board
component's core (the warm thruster LP on the §6.7.4 sequence, recorded at the start from a
run of the closed loop, see lp_sequence.py, or read with ``--lp-sequence FILE``: give one
saved with the current checkout to time an older one). The machine's load is printed first.

Run: python benchmarks/speed/speed_table.py [--duration S] [--rounds N] [--only SUBSTRING]
[--repeat N] [--scenarios DIR] [--lp-sequence FILE]
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from lp_sequence import sequence  # noqa: E402
from platform_real_time_factor import (  # noqa: E402
    bare_plant_simulator,
    loop_simulator,
    station_simulator,
)
from timing import machine_load, median_us, paired_advance  # noqa: E402

from dqdrake.scenario import load_scenario, simulate  # noqa: E402

SCENARIOS = HERE.parents[1] / "scenarios"


def python_share(stats: pstats.Stats) -> float:
    """1 - (time inside AdvanceTo's own C++) / (total profiled time)."""
    total = stats.total_tt
    native = sum(
        tt for (_, _, name), (_, _, tt, _, _) in stats.stats.items() if name.endswith("AdvanceTo>")
    )
    return 1.0 - native / total if total > 0 else float("nan")


def scenario_row(path: Path, duration: float | None, rounds: int) -> tuple:
    """(name, simulated [s], CPU of simulate [s], loop RTF, Python share, bare RTF, loop /
    bare, station RTF, station / bare); the platform columns None for other kinds."""
    scenario = load_scenario(path)
    start = time.process_time()
    result = simulate(scenario, duration=duration)
    cpu = time.process_time() - start
    simulated = result.sim_time_s - getattr(scenario, "start_time", 0.0)
    profiler = cProfile.Profile()
    profiler.enable()
    simulate(load_scenario(path), duration=duration)
    profiler.disable()
    share = python_share(pstats.Stats(profiler))
    simulators = {"bare": bare_plant_simulator(scenario)} if is_platform(scenario) else {}
    simulators["loop"] = loop_simulator(load_scenario(path))
    if is_platform(scenario):
        simulators["station"] = station_simulator(scenario)
    timed = paired_advance(simulators, simulated / rounds, rounds)
    row = [scenario.name, simulated, cpu, timed["loop"][0], share]
    if not is_platform(scenario):
        return (*row, None, None, None, None)
    return (*row, timed["bare"][0], timed["loop"][1], *timed["station"])


def is_platform(scenario) -> bool:
    return getattr(scenario, "kind", None) == "platform"


def component_medians(repeat: int, lp_sequence: Path | None = None) -> dict[str, float]:
    """One call of each on-board component's core at a §6.7.4-like state [us] (the warm LP on
    the §6.7.4 sequence read from ``lp_sequence``, else recorded now)."""
    from dqdrake.algebra import dq_from_pose, euler321_to_quat, quat_exp
    from dqdrake.control.inertia_free import (
        EnvironmentModel,
        InertiaFreeGains,
        adaptation_rates_from_terms,
        dual_force_from_terms,
        tracking_terms,
    )
    from dqdrake.dynamics import error_dual_quaternion
    from dqdrake.estimation import DqMekfImuEstimate, ImuModel, dq_mekf_imu
    from dqdrake.platform.actuators import valve_step
    from dqdrake.platform.allocation.pwm import duty_cycle, schmitt
    from dqdrake.platform.allocation.thruster_lp import ThrusterLp, allocation_matrix
    from dqdrake.platform.allocation.vscmg import Cluster, VscmgAllocation, allocate
    from dqdrake.platform.parameters import PlatformParameters

    p = PlatformParameters()
    q = dq_from_pose(euler321_to_quat(-1.5, 0.02, -0.01), r_I=[3.0, 2.15, -1.006])
    q_D = dq_from_pose(euler321_to_quat(-1.49, 0.0, 0.0), r_I=[3.003, 2.151, 0.0])
    w = np.array([0.005, -0.002, 0.03, 0.01, -0.02, 0.0])
    w_D = np.array([0.0, 0.0, 0.026, 0.0, 0.031, 0.0])
    imu = ImuModel(c=9.8, r_AB_B=p.r_A_CR_S, g_I=[0.0, 0.0, -9.8])
    Q15 = np.diag([7e-7] * 3 + [0.0] * 3 + [2e-6] * 3 + [2e-7] * 3 + [1.6e-5] * 3)
    R8 = np.diag([1e-9] * 4 + [2.5e-7] * 4)
    estimate = DqMekfImuEstimate(q, np.zeros(9), 1e-4 * np.eye(15))
    n_m = np.array([0.01, 0.02, 1.0])

    def filter_step():
        e, _ = dq_mekf_imu.update_pose(estimate, q, R8)
        dq_mekf_imu.propagate(e, w[:3], n_m, 0.01, Q15, imu)

    gains = InertiaFreeGains(0.74 * np.eye(3), 0.2 * np.eye(3), 84.37 * np.eye(3),
                             15 * np.eye(3), 500 * np.eye(7), np.eye(3), np.eye(3))  # fmt: skip
    model = EnvironmentModel(False, False, False)
    v_M = np.array([12.2, -0.09, -0.05, 13.0, -0.42, 16.3, 410.0])

    def controller_step():
        from dqdrake.algebra import dq_translation_in_parent, dual_inertia_from_vector

        terms = tracking_terms(gains, model, error_dual_quaternion(q, q_D), w, w_D, np.zeros(6),
                               q[:4], dq_translation_in_parent(q))  # fmt: skip
        dual_force_from_terms(dual_inertia_from_vector(v_M), np.zeros(6), gains, model, terms)
        adaptation_rates_from_terms(gains, model, terms)

    rng = np.random.default_rng(0)
    q_SI = quat_exp(np.array([0.1, -0.1, 0.5]))
    P = allocation_matrix(p.thruster_directions, p.thruster_positions, q_SI)
    u = P @ (rng.uniform(0, 1, 12) * 1.5 * p.T_max)
    lp = ThrusterLp(p.thruster_directions, p.thruster_positions, 1.5 * p.T_max)
    programs = lp.programs()
    clp_only = ThrusterLp(p.thruster_directions, p.thruster_positions, 1.5 * p.T_max,
                          **({"max_pivots": 0} if hasattr(lp, "max_pivots") else {}))  # fmt: skip
    recorded = sequence(lp_sequence)
    warm = {"k": 0, "basis": getattr(lp, "default_basis", None)}

    def warm_lp_step():
        u_k, q_k = recorded[warm["k"] % len(recorded)]
        warm["k"] += 1
        if warm["basis"] is None:  # an older checkout, timed for comparison: Clp every time
            lp.solve(u_k, q_k, programs)
        else:
            warm["basis"] = lp.solve(u_k, q_k, programs, warm["basis"]).basis

    cluster = Cluster.from_parameters(p)
    config = VscmgAllocation(operational=np.array([1.0, 1.0, 1.0, 0.0]))
    vscmg_state = (np.radians([183.25, 359.37, 124.90, 0]), np.array([188.2, 185.9, 187.6, 0.0]),
                   np.array([0.01, -0.002, 0.05]), np.array([0.01, 0.02, -0.03]))  # fmt: skip
    T = rng.uniform(0.0, 1.2, 12) * p.T_max
    on = np.ones(12, bool)
    tau = np.asarray(p.valve_time_constants)
    x_valves = rng.uniform(0, 1, 12)

    def pwm_step():
        duty_cycle(T, p.T_max, schmitt(on, T, 0.1, 0.075))
        valve_step(x_valves, rng.uniform(0, 1, 12), tau, 2e-3)

    return {
        "DQ-MEKF with IMU, update + propagation (100 Hz)": median_us(filter_step, repeat),
        "inertia-free controller: terms, force, adaptation (100 Hz)": median_us(
            controller_step, repeat
        ),
        "thruster LP, warm, recorded 6.7.4 sequence (100 Hz)": median_us(
            lambda: warm_lp_step(), repeat
        ),
        "thruster LP solve, Clp from scratch (100 Hz)": median_us(
            lambda: clp_only.solve(u, q_SI, programs), repeat
        ),
        "VSCMG allocation, VSCMG mode (100 Hz)": median_us(
            lambda: allocate(cluster, config, *vscmg_state), repeat
        ),
        "PWM/Schmitt duty + exact valve step (per plant step)": median_us(pwm_step, repeat),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0,
                        help="simulated seconds per scenario (0: the full runs)")  # fmt: skip
    parser.add_argument("--rounds", type=int, default=20,
                        help="chunks of the timed run, the systems taking turns")  # fmt: skip
    parser.add_argument("--only", default="", help="only scenarios whose name contains this")
    parser.add_argument("--repeat", type=int, default=2000, help="calls per component median")
    parser.add_argument("--scenarios", type=Path, default=SCENARIOS,
                        help="the scenario folder (an older checkout's, to time it)")  # fmt: skip
    parser.add_argument("--lp-sequence", type=Path, help="the §6.7.4 LP sequence from a file")
    args = parser.parse_args()
    duration = args.duration or None
    print(machine_load())
    columns = (("sim [s]", 8), ("CPU [s]", 8), ("RTF", 6), ("Python", 7), ("bare RTF", 9),
               ("ratio", 6), ("station", 8), ("ratio", 6))  # fmt: skip
    print(f"{'scenario':<52}" + "".join(f" {name:>{width}}" for name, width in columns))
    for path in sorted(args.scenarios.glob(f"*{args.only}*.yaml" if args.only else "*.yaml")):
        name, simulated, cpu, rtf, share, plant, ratio, station, station_ratio = scenario_row(
            path, duration, args.rounds
        )
        row = f"{name:<52} {simulated:8.1f} {cpu:8.2f} {rtf:6.1f} {100 * share:6.0f}%"
        if plant is not None:
            row += f" {plant:9.1f} {ratio:6.3f} {station:8.1f} {station_ratio:6.3f}"
        print(row, flush=True)
    print("\nmedian cost of one call [us]")
    for name, us in component_medians(args.repeat, args.lp_sequence).items():
        print(f"  {name:<62} {us:8.1f}")


if __name__ == "__main__":
    main()
