"""The §3.3.2 orbital scenarios, shortened forms (the full orbit is ~36,900 s)."""

from pathlib import Path

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from dqdrake.scenario import build_diagram, load_scenario, simulate

SCENARIOS = Path(__file__).parents[2] / "scenarios"


@pytest.mark.parametrize(
    ("name", "duration"),
    [
        ("orbit_molniya_ellipse_tracking", 200.0),
        ("orbit_molniya_ellipse_tracking_velocity_free", 100.0),
    ],
)
def test_orbit_tracking_transient_converges(name, duration):
    result = simulate(load_scenario(SCENARIOS / f"{name}.yaml"), duration=duration)
    assert result.status == "completed"
    r = np.linalg.norm(result.logs["error_r_BD_B"], axis=1)
    # r(0) = |[5, 5, 5]| = 8.66 m; measured r(100 s) = 0.32 m (feedback), 0.72 m (free).
    # The relative pose is a difference of ECI poses at ~4e7 m: float64 resolves ~1e-8 m.
    assert r[0] == pytest.approx(np.sqrt(75.0), abs=5e-8)
    assert r[-1] < 0.5 * r[0]
    assert 0.0 < result.metrics["delta_v_m_s"] < 1.0


def _initialized(diagram):
    """The context a Simulator starts from: the default one after its initialization events."""
    simulator = Simulator(diagram)
    simulator.Initialize()
    return simulator.get_context()


def test_known_environment_is_compensated_in_the_control_force():
    # f_c = f^B - f_env (logged, integrated into delta-v) and the plant gets f_c + f_env.
    scenario = load_scenario(SCENARIOS / "orbit_molniya_ellipse_tracking.yaml")
    diagram = build_diagram(scenario)
    station = diagram.GetSubsystemByName("station")
    computer = diagram.GetSubsystemByName("flight_computer")
    assert {"environment", "total_force"} <= {s.get_name() for s in station.GetSystems()}
    assert {"negate_known", "control_force"} <= {s.get_name() for s in computer.GetSystems()}
    context = _initialized(diagram)
    sub = {
        "controller": computer.GetSubsystemByName("controller"),
        "environment": station.GetSubsystemByName("environment"),
        "control_force": computer.GetSubsystemByName("control_force"),
    }
    value = {
        n: system.get_output_port(0).Eval(system.GetMyContextFromRoot(context))
        for n, system in sub.items()
    }
    np.testing.assert_allclose(
        value["control_force"], value["controller"] - value["environment"], rtol=0, atol=1e-9
    )
    assert np.linalg.norm(value["environment"][:3]) > 1.0  # gravity on 100 kg: ~10-100 N


def test_velocity_free_filter_starts_at_the_initial_pose_error():
    scenario = load_scenario(SCENARIOS / "orbit_molniya_ellipse_tracking_velocity_free.yaml")
    diagram = build_diagram(scenario)
    controller = diagram.GetSubsystemByName("flight_computer").GetSubsystemByName("controller")
    # x_p(0) = q_BD(0): z = kd kf (q_BD - x_p) = 0 at t = 0 (§3.3.2), to the last bit (x_p(0)
    # comes from the plant's own pose output and the reference), before and after the
    # initialization events.
    for context in (diagram.CreateDefaultContext(), _initialized(diagram)):
        port = controller.GetOutputPort("filter_output")
        np.testing.assert_array_equal(
            port.Eval(controller.GetMyContextFromRoot(context)), np.zeros(8)
        )


@pytest.mark.parametrize(
    "name",
    [
        "orbit_molniya_approach_circumnavigate_dock",
        "orbit_molniya_approach_circumnavigate_dock_nonadaptive",
    ],
)
def test_approach_phase_transient(name):
    # Shortened form of §5.3.1: the first 100 s of the approach. Measured r(100 s): 4e-4 m
    # (nonadaptive, true M) and 0.12 m (adaptive, from zero estimates).
    result = simulate(load_scenario(SCENARIOS / f"{name}.yaml"), duration=100.0)
    assert result.status == "completed"
    r = np.linalg.norm(result.logs["error_r_BD_B"], axis=1)
    assert r[-1] < 0.1 * r[0]
    estimates = result.logs["mass_inertia_estimate"]
    if name.endswith("nonadaptive"):
        np.testing.assert_array_equal(estimates[-1], [22.0, 0.2, 0.5, 20.0, 0.4, 23.0, 100.0])
    else:
        assert np.all(estimates[0] == 0.0) and estimates[-1, 6] > 0.0


def test_eci_accuracy_choice_shortened():
    # The accuracy choice: the relative pose must change by < 1e-4 m between the chosen accuracy
    # (1e-8) and a 100x tighter one. benchmarks/studies/eci_accuracy.py runs the full orbit
    # (measured: 6.9e-6 m, 5.9e-5 deg over 36,930 s); this is its 300 s form, the initial
    # transient.
    from dqdrake.orbit.scenario.accuracy import compare

    result = compare(SCENARIOS / "orbit_molniya_ellipse_tracking.yaml", duration=300.0)
    assert result["max_position_change_m"] < 1e-4


SEED_DELTA_V_531 = 3.9211  # m/s, §5.3.1 nonadaptive; the adaptive law needs 0.1722 more


@pytest.mark.long
@pytest.mark.parametrize(
    ("name", "seed_delta_v", "rel"),
    [
        ("orbit_molniya_approach_circumnavigate_dock_nonadaptive", SEED_DELTA_V_531, 0.05),
        ("orbit_molniya_approach_circumnavigate_dock", SEED_DELTA_V_531 + 0.1722, 0.10),
    ],
)
def test_approach_circumnavigate_dock_full_run(name, seed_delta_v, rel):
    from dqdrake.orbit.elements import MOLNIYA

    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    result = simulate(scenario)
    assert result.status == "completed"
    m = result.metrics
    # Bars: 5% (nonadaptive) and 10% (adaptive) of the seed. Measured 3.9250 and 4.0958
    # m/s (1e-10 accuracy changes them by 3e-7 relative).
    assert m["delta_v_m_s"] == pytest.approx(seed_delta_v, rel=rel)
    # At the end of each phase: position < 1 cm and attitude < 0.1 deg.
    ends = scenario.reference.relative_motion.phase_ends(MOLNIYA.mean_motion())
    r = np.linalg.norm(result.logs["error_r_BD_B"], axis=1)
    angle = result.logs["error_attitude_error_deg"].ravel()
    for t_end in ends:
        k = min(np.searchsorted(result.times, t_end) - 1, len(result.times) - 1)
        assert r[k] < 0.01 and angle[k] < 0.1, (t_end, r[k], angle[k])
    # Proposition 4: this reference does not excite v(M) (seed: sigma_min = 1.5e-6; measured
    # 7e-7), so nothing is reported as identified.
    assert m["identification_min_singular_value"] < 1e-4
    assert m["identified_mass_kg"] is None
