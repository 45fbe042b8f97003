"""The allocators as 100 Hz systems: held outputs equal the cores; the LP's policies and
configuration variants; the LP's warm basis as context state."""

from pathlib import Path

import numpy as np
import pytest
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RollPitchYaw, RotationMatrix
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from dqdrake.platform.allocation.allocators import ThrusterAllocator, VscmgAllocator
from dqdrake.platform.allocation.thruster_lp import ThrusterLp, allocation_matrix
from dqdrake.platform.allocation.vscmg import Cluster, VscmgAllocation, allocate
from dqdrake.platform.parameters import PlatformParameters

P0 = PlatformParameters()
CLUSTER = Cluster.from_parameters(P0)


def two_plus_one(tau_S, q_SI):
    """§6.3.4, §6.4.3 by hand: tau^S with its inertial x, y components zeroed (R_IS by Drake)."""
    R_IS = RotationMatrix(Quaternion(q_SI)).matrix()
    tau_I = R_IS @ tau_S
    return R_IS.T @ np.array([0.0, 0.0, tau_I[2]])


# The upper stage tilted (roll 0.1 rad, pitch -0.08 rad, yaw 0.4 rad), so that a body torque
# has inertial x-y components for the 2+1 rule to remove.
Q_TILTED = RollPitchYaw(0.1, -0.08, 0.4).ToQuaternion().wxyz()


def step(system, context):
    update = system.EvalUniquePeriodicDiscreteUpdate(context)
    for group in range(update.num_groups()):
        context.SetDiscreteState(group, update.get_vector(group).CopyToVector())


def test_vscmg_allocator_holds_the_core_commands():
    config = VscmgAllocation(operational=np.array([1.0, 1.0, 1.0, 0.0]))
    system = VscmgAllocator(CLUSTER, config)
    context = system.CreateDefaultContext()
    inputs = {
        "torque_command": np.array([0.01, -0.02, 0.03]),
        "gamma": np.radians([183.25, 359.37, 124.90, 0.0]),
        "Omega": np.array([188.2, 185.9, 187.6, 0.0]),
        "omega_SI_S": np.array([0.01, 0.0, 0.05]),
        "q_SI": np.array([1.0, 0, 0, 0]),
    }
    for name, value in inputs.items():
        system.GetInputPort(name).FixValue(context, value)
    step(system, context)
    a = allocate(
        CLUSTER,
        config,
        inputs["gamma"],
        inputs["Omega"],
        inputs["omega_SI_S"],
        inputs["torque_command"],
    )
    np.testing.assert_allclose(
        system.GetOutputPort("gimbal_rate_command").Eval(context), a.gamma_dot
    )
    np.testing.assert_allclose(
        system.GetOutputPort("wheel_acceleration_command").Eval(context), a.Omega_dot
    )
    np.testing.assert_allclose(
        system.GetOutputPort("diagnostics").Eval(context), [a.sigma_c, a.cond_D, 0.0]
    )
    owed = context.get_discrete_state(0).get_value()[11:]
    np.testing.assert_array_equal(owed, 0.0)  # compensation off: nothing is owed


def test_deadzone_compensation_issues_pulses_whose_mean_is_the_core_command():
    deadzone = P0.gimbal_rate_deadzone
    config = VscmgAllocation(
        operational=np.array([1.0, 1.0, 1.0, 0.0]),
        deadzone_compensation_deg_s=np.degrees(deadzone),
    )
    system = VscmgAllocator(CLUSTER, config)
    context = system.CreateDefaultContext()
    inputs = {
        "torque_command": np.array([0.004, -0.003, 0.005]),  # every core command in the zone
        "gamma": np.radians([183.25, 359.37, 124.90, 0.0]),
        "Omega": np.array([188.2, 185.9, 187.6, 0.0]),
        "omega_SI_S": np.zeros(3),
        "q_SI": np.array([1.0, 0, 0, 0]),
    }
    for name, value in inputs.items():
        system.GetInputPort(name).FixValue(context, value)
    gamma, Omega, tau = inputs["gamma"], inputs["Omega"], inputs["torque_command"]
    core = allocate(CLUSTER, config, gamma, Omega, np.zeros(3), tau).gamma_dot
    assert np.all(np.abs(core[:3]) < deadzone) and np.all(core[:3] != 0.0)
    issued = []
    for _ in range(500):
        step(system, context)
        issued.append(system.GetOutputPort("gimbal_rate_command").Eval(context))
    issued = np.array(issued)
    assert np.all((issued == 0.0) | (np.abs(issued) >= deadzone))
    # Over 5 s the executed angle is within one pulse (deadzone x 10 ms) of the commanded one.
    np.testing.assert_array_less(np.abs(issued.sum(0) - 500 * core) * 0.01, deadzone * 0.01)


def test_two_plus_one_vscmg_allocator_steers_the_vertical_inertial_torque():
    # §6.3.4: with the stage tilted, only the inertial-vertical part of tau^S_c is allocated.
    config = VscmgAllocation(operational=np.array([1.0, 1.0, 1.0, 0.0]))
    system = VscmgAllocator(CLUSTER, config, two_plus_one=True)
    context = system.CreateDefaultContext()
    tau = np.array([0.01, -0.02, 0.03])
    gamma, Omega = np.radians([183.25, 359.37, 124.90, 0.0]), np.array([188.2, 185.9, 187.6, 0.0])
    for name, value in [
        ("torque_command", tau),
        ("gamma", gamma),
        ("Omega", Omega),
        ("omega_SI_S", np.zeros(3)),
        ("q_SI", Q_TILTED),
    ]:
        system.GetInputPort(name).FixValue(context, value)
    step(system, context)
    want = allocate(CLUSTER, config, gamma, Omega, np.zeros(3), two_plus_one(tau, Q_TILTED))
    given = allocate(CLUSTER, config, gamma, Omega, np.zeros(3), tau)
    assert np.linalg.norm(want.gamma_dot - given.gamma_dot) > 0.1 * np.linalg.norm(want.gamma_dot)
    np.testing.assert_allclose(
        system.GetOutputPort("gimbal_rate_command").Eval(context), want.gamma_dot, rtol=1e-12
    )
    np.testing.assert_allclose(
        system.GetOutputPort("wheel_acceleration_command").Eval(context), want.Omega_dot, rtol=1e-12
    )


def make_lp(policy="stop"):
    return ThrusterLp(P0.thruster_directions, P0.thruster_positions, 1.5 * P0.T_max, policy=policy)


@pytest.mark.parametrize("configuration", ["5dof", "3dof", "2+1dof"])
def test_thruster_allocator_produces_the_variant_of_the_command(configuration):
    system = ThrusterAllocator(make_lp(), configuration=configuration)
    context = system.CreateDefaultContext()
    q = Q_TILTED
    u = np.array([0.5, -0.3, 0.05, -0.04, 0.2])
    system.GetInputPort("force_torque_command").FixValue(context, u)
    system.GetInputPort("q_SI").FixValue(context, q)
    step(system, context)
    T = system.GetOutputPort("thrust_command").Eval(context)
    produced = allocation_matrix(P0.thruster_directions, P0.thruster_positions, q) @ T
    want = u.copy()
    if configuration == "3dof":
        want[:2] = 0.0
    elif configuration == "2+1dof":
        want[2:] = two_plus_one(u[2:], q)
        # The rule changes this command's torque by 0.07 N m (of 0.21 N m).
        assert np.linalg.norm(want[2:] - u[2:]) > 0.05, want - u
    np.testing.assert_allclose(produced, want, atol=1e-9)
    assert system.GetOutputPort("lp_status").Eval(context)[0] == 1.0


def test_infeasible_command_under_each_policy():
    u = np.array([50.0, 0.0, 0.0, 0.0, 0.0])
    for policy in ("stop", "least_violation"):
        system = ThrusterAllocator(make_lp(policy))
        context = system.CreateDefaultContext()
        system.GetInputPort("force_torque_command").FixValue(context, u)
        system.GetInputPort("q_SI").FixValue(context, [1.0, 0, 0, 0])
        step(system, context)
        feasible, violation, count = system.GetOutputPort("lp_status").Eval(context)
        assert feasible == 0.0 and count == 1.0
        assert system.GetOutputPort("first_infeasible_time").Eval(context)[0] == 0.0
        T = system.GetOutputPort("thrust_command").Eval(context)
        if policy == "stop":
            assert system.stop_reason(context) == "thruster LP infeasible at t=0.00 s"
            assert np.all(T == 0.0) and violation == 50.0  # nothing of u produced
        else:
            assert system.stop_reason(context) is None
            assert 0.0 < violation < 50.0 and T.max() > 0.0


def test_each_context_solves_in_its_own_lp_workspace():
    # The LP's programs are scratch held per context (a cache entry), not by the system, and
    # its basis is the context's state (an infeasible update keeps it): a cloned context, or
    # another one stepped in between, solves exactly as a fresh one.
    system = ThrusterAllocator(make_lp("least_violation"))
    q = np.array([np.cos(0.2), 0.0, 0.0, np.sin(0.2)])

    def stepped(context, u):
        system.GetInputPort("force_torque_command").FixValue(context, u)
        system.GetInputPort("q_SI").FixValue(context, q)
        step(system, context)
        return system.GetOutputPort("thrust_command").Eval(context).copy()

    u = np.array([0.5, -0.3, 0.0, 0.0, 0.2])
    fresh = stepped(system.CreateDefaultContext(), u)
    first = system.CreateDefaultContext()
    clone = first.Clone()
    stepped(first, np.array([50.0, 0.0, 0.0, 0.0, 0.0]))  # infeasible: the slack program
    np.testing.assert_array_equal(stepped(clone, u), fresh)
    np.testing.assert_array_equal(stepped(first, u), fresh)


RECORDED = np.load(Path(__file__).parent / "data" / "thruster_lp_sequence.npz")


class SpyLp(ThrusterLp):
    """The LP, noting the basis each solve is given (test only)."""

    def __init__(self):
        super().__init__(P0.thruster_directions, P0.thruster_positions, 1.5 * P0.T_max)
        self.given, self.returned = [], []

    def solve(self, u, q_SI, programs=None, basis=None, T_upper=None):
        result = super().solve(u, q_SI, programs, basis, T_upper)
        self.given.append(np.array(basis))
        self.returned.append(result)
        return result


def test_each_update_starts_from_the_basis_of_the_last_one_of_its_context():
    # Two contexts stepped in turn, along the recording's first and second thirds: each
    # update starts from its own context's last basis (the default one at first).
    lp = SpyLp()
    system = ThrusterAllocator(lp)
    contexts = [system.CreateDefaultContext(), system.CreateDefaultContext()]
    last = [lp.default_basis, lp.default_basis]
    for k in range(300):
        for i, context in enumerate(contexts):
            u, q = RECORDED["u"][k + 800 * i], RECORDED["q_SI"][k + 800 * i]
            system.GetInputPort("force_torque_command").FixValue(context, u)
            system.GetInputPort("q_SI").FixValue(context, q)
            step(system, context)
            np.testing.assert_array_equal(lp.given[-1], last[i])
            last[i] = lp.returned[-1].basis
            np.testing.assert_array_equal(context.get_discrete_state(1).get_value(), last[i])
    # Warm: most updates keep the basis (measured: 72% of the whole recording).
    assert np.mean([r.pivots == 0 for r in lp.returned]) > 0.6


def recorded_loop():
    """The allocator fed the recorded u and q_SI (sample k held from (k - 1/2) 10 ms to
    (k + 1/2) 10 ms, so that the update at k 10 ms reads it), its thrusts logged every 10 ms."""
    builder = DiagramBuilder()
    t = 0.01 * (np.arange(len(RECORDED["t"])) - 0.5)
    sources = {}
    for name in ("u", "q_SI"):
        signal = PiecewisePolynomial.ZeroOrderHold(t, RECORDED[name].T)
        sources[name] = builder.AddSystem(TrajectorySource(signal))
    allocator = builder.AddSystem(ThrusterAllocator(make_lp("least_violation")))
    builder.Connect(sources["u"].get_output_port(), allocator.GetInputPort("force_torque_command"))
    builder.Connect(sources["q_SI"].get_output_port(), allocator.GetInputPort("q_SI"))
    logger = LogVectorOutput(allocator.GetOutputPort("thrust_command"), builder, 0.01)
    return builder.Build(), logger


def test_a_fresh_default_context_reproduces_a_run_bit_for_bit():
    # The warm basis lives in the context: two simulators of one diagram, one advanced in the
    # middle of the other's run, log the same thrusts as a run alone, and as the core solved
    # along the sequence from the default basis.
    diagram, logger = recorded_loop()
    runs = [Simulator(diagram) for _ in range(3)]
    runs[0].AdvanceTo(4.005)
    runs[1].AdvanceTo(1.505)
    runs[2].AdvanceTo(4.005)
    runs[1].AdvanceTo(4.005)
    logs = [logger.FindLog(run.get_context()).data() for run in runs]
    np.testing.assert_array_equal(logs[0], logs[1])
    np.testing.assert_array_equal(logs[0], logs[2])
    lp, basis, core = make_lp("least_violation"), None, []
    for u, q in zip(RECORDED["u"][:400], RECORDED["q_SI"][:400], strict=True):
        result = lp.solve(u, q, None, basis)
        basis = result.basis
        core.append(result.T)
    # The log at t_k holds the update at t_(k-1) (a step's publish precedes the next step's
    # update); at 0, the default state.
    np.testing.assert_array_equal(logs[0][:, 1:].T, np.array(core))
