"""The quadrotor station starts itself in its initial state (the default context and its
initialization events hold it, nothing is set from outside) and refuses an initial state that
contradicts the vehicle or its mount; a scenario's diagram starts every station there."""

from pathlib import Path

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from dqdrake.config import ConfigError
from dqdrake.quadrotor import QuadrotorInitialState, QuadrotorParameters, QuadrotorStation
from dqdrake.scenario import build_diagram, load_scenario
from dqdrake.scenario.loading import parse_scenario
from dqdrake.systems import collect_logs

ROOT = Path(__file__).parents[2]
HOVER = ROOT / "scenarios" / "quadrotor_hover_step.yaml"
REORIENTATION = ROOT / "scenarios" / "quadrotor_large_reorientation.yaml"
P = QuadrotorParameters()
# A tilted, turning, moving start with unequal rotor speeds.
Q = np.array([0.9, 0.1, -0.3, 0.2]) / np.linalg.norm([0.9, 0.1, -0.3, 0.2])
X0 = QuadrotorInitialState(
    r_BI_I=np.array([0.5, -1.0, 3.0]),
    q_BI=Q,
    omega_BI_B=np.array([0.3, -0.2, 0.1]),
    v_BI_I=np.array([1.0, 0.5, -0.2]),
    rotor_speed=np.array([500.0, 600.0, 550.0, 580.0]),
)


def _body_state(x: QuadrotorInitialState) -> np.ndarray:
    return np.concatenate((x.q_BI, x.r_BI_I, x.omega_BI_B, x.v_BI_I))


def test_default_context_holds_the_pose_and_initialization_the_velocities():
    """The plant's default positions are the initial pose; its initialization event sets the
    velocities and rotor speeds (a MultibodyPlant has no default velocities)."""
    station = QuadrotorStation(P, X0)
    context = station.CreateDefaultContext()
    station.GetInputPort("duty").FixValue(context, np.full(4, P.u_0))
    x = station.GetOutputPort("body_state").Eval(context)
    np.testing.assert_allclose(x[0:7], _body_state(X0)[0:7], atol=1e-15)
    station.ExecuteInitializationEvents(context)
    np.testing.assert_allclose(
        station.GetOutputPort("body_state").Eval(context), _body_state(X0), atol=1e-14
    )
    np.testing.assert_array_equal(
        station.GetOutputPort("rotor_speed").Eval(context), X0.rotor_speed
    )


def test_rotors_start_at_hover_speed_unless_given():
    station = QuadrotorStation(P)
    context = station.CreateDefaultContext()
    station.ExecuteInitializationEvents(context)
    np.testing.assert_array_equal(station.GetOutputPort("rotor_speed").Eval(context), P.omega_0)
    np.testing.assert_array_equal(
        station.GetOutputPort("body_state").Eval(context), [1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0]
    )


def test_fixed_base_is_welded_at_the_initial_pose():
    x0 = QuadrotorInitialState(r_BI_I=np.array([0.0, 0.0, 2.0]), q_BI=Q)
    station = QuadrotorStation(P, x0, fixed_base=True)
    context = station.CreateDefaultContext()
    np.testing.assert_allclose(
        station.GetOutputPort("body_state").Eval(context), _body_state(x0), atol=1e-15
    )
    plant_context = station.plant.GetMyContextFromRoot(context)
    X_IB = station.plant.EvalBodyPoseInWorld(plant_context, station.airframe)
    np.testing.assert_allclose(X_IB.translation(), x0.r_BI_I)
    np.testing.assert_allclose(X_IB.rotation().ToQuaternion().wxyz(), Q, atol=1e-15)


@pytest.mark.parametrize(
    ("change", "fixed_base", "message"),
    [
        ({"rotor_speed": np.array([560.0, 560.0, 1200.0, 560.0])}, False, "rotor_speed"),
        ({"rotor_speed": np.array([560.0, -1.0, 560.0, 560.0])}, False, "rotor_speed"),
        ({"rotor_speed": np.array([560.0, 560.0, 560.0])}, False, "rotor_speed"),
        ({"omega_BI_B": np.array([0.0, 0.0, 0.1])}, True, "omega_BI_B must be zero"),
        ({"v_BI_I": np.array([0.1, 0.0, 0.0])}, True, "v_BI_I must be zero"),
    ],
)
def test_an_initial_state_that_contradicts_the_vehicle_or_mount_is_refused(
    change, fixed_base, message
):
    x0 = QuadrotorInitialState(**change)
    with pytest.raises(ValueError, match=f"initial_state.{message}"):
        QuadrotorStation(P, x0, fixed_base=fixed_base)


def test_scenario_rotor_speeds_are_checked_against_the_vehicle():
    text = HOVER.read_text().replace(
        "  v_BI_I: [0.0, 0.0, 0.0]\n", "  v_BI_I: [0.0, 0.0, 0.0]\n  rotor_speed: [1, 2, 3, 1101]\n"
    )
    with pytest.raises(ConfigError, match=r"^x: initial_state.rotor_speed must be 4 speeds"):
        parse_scenario(text, source="x")


@pytest.mark.parametrize("path", [HOVER, REORIENTATION], ids=lambda p: p.stem)
def test_a_plain_simulator_starts_every_station_in_the_initial_state(path):
    """No context is written from outside: Simulator(build_diagram(s)) logs the scenario's
    initial state (with a velocity, to see the initialization event) at t = 0."""
    s = load_scenario(path)
    s.initial_state.omega_BI_B = np.array([0.2, -0.1, 0.3])
    s.initial_state.v_BI_I = np.array([0.5, 0.0, -0.1])
    diagram = build_diagram(s)
    simulator = Simulator(diagram)
    simulator.Initialize()
    _, logs = collect_logs(diagram, simulator.get_context())
    for c in s.controllers:
        p = f"{c.name}_" if c.name else ""
        np.testing.assert_array_equal(logs[f"{p}rotor_speed"][0], s.vehicle.omega_0)
        np.testing.assert_allclose(
            logs[f"{p}body_state"][0], _body_state(s.initial_state), atol=1e-15
        )


def test_the_run_monitor_reads_every_logged_signal():
    diagram = build_diagram(load_scenario(REORIENTATION))
    monitor = diagram.GetSubsystemByName("run_monitor")
    _, logs = collect_logs(diagram, diagram.CreateDefaultContext())
    assert monitor.monitored() == list(logs)
