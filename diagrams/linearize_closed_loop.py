"""Linear analysis of a §3.3.1 loop: the velocity-feedback law of Eq. (79) (by default) or the
velocity-free law of Eq. (82) with its filter around a free rigid body, with the scenario's
gains, mass and inertia and its reference held still (omega and v amplitudes zero), so that
the loop converges to an equilibrium.

The loop (reference, station, flight computer; no loggers) is built from the scenario file by
``build_linear_analysis_loop``, simulated from the scenario's initial state, and linearised
through AutoDiffXd twice: Drake's ``FirstOrderTaylorApproximation`` at the simulated state,
and ``Linearize`` at the exact equilibrium (the chaser at rest at the reference's pose). The
script prints the poles of each (the chaser's 12, and the filter's 8 more for Eq. 82; the
reference's 8 states and the norm of the plant's quaternion give eigenvalues 0, left out)
beside the hand-derived ones.

    python diagrams/linearize_closed_loop.py [--duration 300]
        [--scenario scenarios/rigid_body_sinusoidal_tracking_velocity_free_kf10.yaml]
"""

import argparse
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.primitives import FirstOrderTaylorApproximation

from dqdrake.orbit.linear_analysis import (
    build_linear_analysis_loop,
    equilibrium_context,
    hand_derived_poles,
    linearize_loop,
    loop_poles,
)
from dqdrake.scenario import load_scenario, simulator_config

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "rigid_body_sinusoidal_tracking.yaml"


def take_nearest(remaining: list[complex], value: complex) -> complex:
    """Remove and return the pole of ``remaining`` nearest ``value`` (each pole pairs once)."""
    return remaining.pop(int(np.argmin([abs(z - value) for z in remaining])))


def main(argv=None) -> dict[str, np.ndarray]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=300.0, help="simulated seconds")
    parser.add_argument(
        "--scenario", type=Path, default=SCENARIO, help="a §3.3.1 scenario (Eq. 79 or 82)"
    )
    args = parser.parse_args(argv)
    s = load_scenario(args.scenario)
    s.reference.omega_amplitude = np.zeros(3)
    s.reference.v_amplitude = np.zeros(3)
    diagram = build_linear_analysis_loop(s)

    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config(s), simulator)
    simulator.AdvanceTo(args.duration)
    simulated = simulator.get_context()
    equilibrium = equilibrium_context(diagram)
    equilibrium.SetTime(simulated.get_time())
    offset = simulated.get_continuous_state_vector().CopyToVector() - (
        equilibrium.get_continuous_state_vector().CopyToVector()
    )
    taylor = FirstOrderTaylorApproximation(diagram, simulated)
    poles = {
        "taylor": loop_poles(diagram, simulated, taylor.A()),
        "linearize": loop_poles(diagram, equilibrium, linearize_loop(diagram, equilibrium).A()),
    }
    hand = hand_derived_poles(s)
    poles["hand"] = np.concatenate(list(hand.values()))

    gains = ", ".join(
        f"{k} = {getattr(s.controller, k)}" for k in ("kp", "kd", "kf") if hasattr(s.controller, k)
    )
    print(f"{s.name} with a constant reference ({gains})")
    print(f"state after {args.duration:g} s: max |x - x_eq| = {np.abs(offset).max():.3g}")
    print(f"{'mode':<34} {'hand-derived':>22} {'Linearize (x_eq)':>22} {'Taylor (simulated)':>22}")
    worst = {"linearize": 0.0, "taylor": 0.0}
    unpaired = {k: list(poles[k]) for k in worst}
    for mode, pair in hand.items():
        for value in pair:
            found = {k: take_nearest(unpaired[k], value) for k in worst}
            for k in worst:
                worst[k] = max(worst[k], abs(found[k] - value))
            row = [f"{z.real:+.6f} {z.imag:+.6f}j" for z in (value, *found.values())]
            print(f"{mode:<34} {row[0]:>22} {row[1]:>22} {row[2]:>22}")
    print(
        f"largest distance to the hand-derived poles: Linearize {worst['linearize']:.2g}, "
        f"Taylor {worst['taylor']:.2g}"
    )
    return poles


if __name__ == "__main__":
    main()
