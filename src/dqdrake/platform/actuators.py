"""The platform's actuators around the MultibodyPlant: thruster valves and forces, the VSCMG
servo and the balance-mass drive (seed §6.2 items 1, 9, 10; §6.3.2, §6.3.5).

Thrusters: valve commands -> an optional stuck-valve fault -> a first-order lag per valve
(§6.2 item 1) -> thrust 1.1 T_max x opening (item 10) -> one spatial force on the upper stage
(the sum of the twelve thrusts along their S axes at their S positions, applied at CR). With a
plant step the lag is exact over each step for a command given as the fraction of the step the
valve is open (opening at the step's start; 0 closed, 1 open), and the plant is pushed by each
valve's mean opening over the step, so its impulse is exact (:class:`ValveStepInputs` and
:func:`make_valve_lag` or :func:`make_held_valve_lag`); without one the lag is Drake's
FirstOrderLowPassFilter of a 0/1 command.

VSCMG servo: the commanded gimbal rates and wheel accelerations are shaped (the +-4 deg/s
gimbal-rate deadzone, the +-25 deg/s and +-74 rad/s^2 limits, zero for a non-operational unit)
and tracked by motor torques on the gimbal and wheel joints. The seed assumes perfect tracking
(its assumption 16); a real gimbal has finite bandwidth, so here each gimbal is a PD loop of
bandwidth omega_b and damping zeta on the integrated command,

    tau_g = I_cg (omega_b^2 (gamma_ref - gamma) + 2 zeta omega_b (gamma_dot_c - gamma_dot)),
    gamma_ref' = gamma_dot_c,

and each wheel a speed loop with feedforward, tau_w = I_ws (Omega_dot_c + k_w (Omega_ref -
Omega)), Omega_ref' = Omega_dot_c. The loop is linear in [command, plant state], so it is one
Drake LinearSystem (discrete at the plant step, or continuous for a continuous plant): no
Python runs per plant step. The gimbal loop closes at omega_b (a second-order response to the
commanded rate); commands below omega_b/(2 pi) are tracked with a small lag.

"""

import dataclasses as dc
import math

import numpy as np
import pydrake.symbolic as sym
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import Propeller, PropellerInfo
from pydrake.systems.framework import (
    BasicVector,
    Context,
    DiagramBuilder,
    InputPort,
    OutputPort,
)
from pydrake.systems.primitives import (
    LinearSystem,
    MatrixGain,
    Multiplexer,
    Saturation,
    SymbolicVectorSystem,
)

import dqdrake.compiled as compiled
from dqdrake.algebra.any_scalar import clip_float
from dqdrake.compiled import kernel
from dqdrake.platform.multibody import N_VSCMG, PlatformModel
from dqdrake.systems.lean_leaf_system import LeanLeafSystem


@dc.dataclass(frozen=True)
class ValveFault:
    """Thruster ``thruster`` (1-12) stuck ``closed`` or ``open`` for start <= t < end [s]."""

    thruster: int
    start: float
    end: float
    stuck: str = "closed"

    def __post_init__(self) -> None:
        if not 1 <= self.thruster <= 12:
            raise ValueError(f"thruster must be 1-12, got {self.thruster}")
        if self.stuck not in ("closed", "open"):
            raise ValueError(f"stuck must be closed or open, got {self.stuck!r}")
        if not self.end > self.start:
            raise ValueError(f"end must be after start, got [{self.start}, {self.end}]")


def make_valve_faults(faults: list[ValveFault]) -> SymbolicVectorSystem:
    """Valve commands with stuck valves overridden: a SymbolicVectorSystem of the time.

    .. pydrake_system::

        name: valve_faults
        input_ports:
        - u0
        output_ports:
        - y0

    ``u0``: the valve commands (12); ``y0``: the commands applied, 1 (open) or 0 (closed)
    for a valve stuck at time t, the command otherwise."""
    t = sym.Variable("t")
    u = sym.MakeVectorVariable(12, "valve_command")
    y = list(u)
    for f in faults:
        stuck = 1.0 if f.stuck == "open" else 0.0
        i = f.thruster - 1
        y[i] = sym.if_then_else(sym.logical_and(t >= f.start, t < f.end), stuck, y[i])
    return SymbolicVectorSystem(time=t, input=u, output=_expressions(y))


class ValveFaults(LeanLeafSystem):
    """Valve commands with stuck valves overridden.

    .. pydrake_system::

        name: ValveFaults
        input_ports:
        - valve_command (optional)
        output_ports:
        - valve_command_applied

    ``valve_command`` unconnected: every valve closed. (For a continuous plant:
    :func:`make_valve_faults` is the same in a library system, but Drake's SymbolicVectorSystem
    cannot be part of a diagram with continuous state.)
    """

    def __init__(self, faults: list[ValveFault]) -> None:
        super().__init__()
        self._faults = list(faults)
        self._u = self.DeclareVectorInputPort("valve_command", 12)
        # Without faults the output is a function of the command only: computed when it changes.
        depends = {self._u.ticket()} | ({self.time_ticket()} if self._faults else set())
        self.DeclareVectorOutputPort(
            "valve_command_applied", 12, self._calc, prerequisites_of_calc=depends
        )

    def _calc(self, context: Context, output: BasicVector) -> None:
        u = self._u.Eval(context).copy() if self._u.HasValue(context) else np.zeros(12)
        t = context.get_time()
        for f in self._faults:
            if f.start <= t < f.end:
                u[f.thruster - 1] = 1.0 if f.stuck == "open" else 0.0
        output.SetFromVector(u)


def valve_step(x0, fraction, tau, h) -> tuple:
    """(x(h), mean of x over [0, h]) for x' = (u - x) / tau with u = 1 on [0, fraction h) and
    u = 0 after: x = u + (x_a - u) e^(-s / tau) on each piece, whose integral over a piece of
    length d is u d + (x_a - u) tau (1 - e^(-d / tau))."""
    d_open = np.clip(fraction, 0.0, 1.0) * h
    d_closed = h - d_open
    e_open, e_closed = np.exp(-d_open / tau), np.exp(-d_closed / tau)
    x_mid = 1.0 + (x0 - 1.0) * e_open
    area = d_open + (x0 - 1.0) * tau * (1.0 - e_open) + x_mid * tau * (1.0 - e_closed)
    return x_mid * e_closed, area / h


@kernel
def _step_inputs(fraction, tau, h, out):
    """ValveStepInputs' output, :func:`valve_step` from x0 = 0 per valve, compiled."""
    n = len(tau)
    for i in range(n):
        d_open = min(max(fraction[i], 0.0), 1.0) * h
        e_open, e_closed = math.exp(-d_open / tau[i]), math.exp(-(h - d_open) / tau[i])
        x_mid = 1.0 - e_open
        out[i] = x_mid * e_closed
        area = d_open - tau[i] * (1.0 - e_open) + x_mid * tau[i] * (1.0 - e_closed)
        out[n + i] = area / h


class ValveStepInputs(LeanLeafSystem):
    """What a step's command adds to the valves' opening: the end opening and the mean
    opening over the step of a valve that starts it closed (:func:`valve_step` from 0).

    .. pydrake_system::

        name: ValveStepInputs
        input_ports:
        - valve_command
        output_ports:
        - step_inputs

    The lag is linear in the opening, so a step from x0 ends at e^(-h/tau) x0 plus the first
    (12) and has the mean (tau/h)(1 - e^(-h/tau)) x0 plus the second (12)
    (:func:`make_valve_lag`, :func:`make_held_valve_lag`). Computed when the command changes
    only."""

    def __init__(self, tau: np.ndarray, h: float) -> None:
        super().__init__()
        self._tau, self._h = np.array(tau, float), float(h)
        self._u = self.DeclareVectorInputPort("valve_command", 12)
        self.DeclareVectorOutputPort(
            "step_inputs", 24, self._calc, prerequisites_of_calc={self._u.ticket()}
        )

    def _calc(self, context: Context, out: BasicVector) -> None:
        if compiled.ENABLED:
            _step_inputs(self._u.Eval(context), self._tau, self._h, out.get_mutable_value())
            return
        out.SetFromVector(
            np.concatenate(valve_step(np.zeros(12), self._u.Eval(context), self._tau, self._h))
        )


def _expressions(a) -> np.ndarray:
    """Variables and expressions as an array of symbolic Expressions."""
    return np.array([e if isinstance(e, sym.Expression) else sym.Expression(e) for e in a])


def _lag_matrices(tau: np.ndarray, h: float) -> tuple:
    """e^(-h/tau) and (tau/h)(1 - e^(-h/tau)): a step's end opening and mean opening per unit
    of the opening at its start."""
    a = np.exp(-h / tau)
    return a, tau / h * (1.0 - a)


def make_valve_lag(tau: np.ndarray, h: float) -> LinearSystem:
    """The valves' first-order lag, exact over each step of ``h`` seconds (§6.2 item 1), for
    a discrete plant: a discrete LinearSystem of the opening x (12), fed by
    :class:`ValveStepInputs`,

        x[n + 1] = e^(-h/tau) x[n] + s_end,   y = (tau/h)(1 - e^(-h/tau)) x[n] + s_mean,

    whose output y is each valve's mean opening over the step that starts at the current step
    instant, from the opening then and that step's command, as a discrete plant reads it at
    that instant. ``tau``: the time constants [s] (12)."""
    a, c = _lag_matrices(np.array(tau, float), h)
    eye, zeros = np.eye(12), np.zeros((12, 12))
    return LinearSystem(np.diag(a), np.hstack((eye, zeros)), np.diag(c),
                        np.hstack((zeros, eye)), time_period=h)  # fmt: skip


def make_held_valve_lag(tau: np.ndarray, h: float) -> LinearSystem:
    """The valves' lag, exact over each step of ``h`` seconds, for a continuous plant (whose
    integrator reads the opening anywhere inside the step): a discrete LinearSystem of state
    [x (12), m (12)], the opening at the step instant and the mean opening over the step that
    starts there, both computed at the step instant from the :class:`ValveStepInputs` then;
    its output is m, one value over the whole step."""
    a, c = _lag_matrices(np.array(tau, float), h)
    zeros = np.zeros((12, 12))
    A = np.block([[np.diag(a), zeros], [np.diag(c), zeros]])
    C = np.hstack((zeros, np.eye(12)))
    return LinearSystem(A, np.eye(24), C, np.zeros((12, 24)), time_period=h)


def make_thruster_forces(model: PlatformModel) -> Propeller:
    """The twelve thrusts as spatial forces on the upper stage: Drake's Propeller, one
    thruster frame per thruster at r^S_Ti/CR with its z axis along d^S_Ti (Eqs. 241, 243),
    thrust_ratio 1 (the command is T_i [N]) and no moment."""
    p = model.parameters
    infos = [
        PropellerInfo(
            model.upper_stage.index(),
            RigidTransform(RotationMatrix.MakeFromOneVector(d, 2), r),
            1.0,
            0.0,
        )
        for r, d in zip(p.thruster_positions, p.thruster_directions, strict=True)
    ]
    return Propeller(infos)


def thruster_wrench_matrix(p) -> np.ndarray:
    """B (6 x 12): [sum f^S_Ti; sum r^S_Ti/CR x f^S_Ti] = B T (Eqs. 241, 243)."""
    return np.vstack(
        (p.thruster_directions.T, np.cross(p.thruster_positions, p.thruster_directions).T)
    )


@dc.dataclass(frozen=True)
class ServoGains:
    """Gimbal loop bandwidth [Hz] and damping, wheel speed-loop bandwidth [Hz]."""

    gimbal_bandwidth_hz: float = 10.0
    gimbal_damping: float = 0.7
    wheel_bandwidth_hz: float = 5.0


class VscmgCommandShaper(LeanLeafSystem):
    """Commanded gimbal rates and wheel accelerations as the hardware delivers them.

    .. pydrake_system::

        name: VscmgCommandShaper
        input_ports:
        - gimbal_rate_command (optional)
        - wheel_acceleration_command (optional)
        output_ports:
        - shaped_command
        - gimbal_rate_command_applied

    ``shaped_command`` is [gamma_dot_c (4), Omega_dot_c (4)] and
    ``gimbal_rate_command_applied`` its first four entries: |gamma_dot| below the deadzone
    (§6.2 item 9) becomes 0, then both are limited (§6.3.2); a non-operational unit (§6.3.5)
    gets zeros. An unconnected command is zero (the servo holds the gimbals and wheels).
    """

    def __init__(self, model: PlatformModel, operational=(True, True, True, True)) -> None:
        super().__init__()
        p = model.parameters
        self._deadzone, self._rate_limit = p.gimbal_rate_deadzone, p.gimbal_rate_limit
        self._accel_limit = p.wheel_acceleration_limit
        on = np.asarray(operational, dtype=float)
        if on.shape != (N_VSCMG,):
            raise ValueError(f"operational must have {N_VSCMG} entries")
        self._on, self._on_array = on.tolist(), on
        self._rate = self.DeclareVectorInputPort("gimbal_rate_command", N_VSCMG)
        self._accel = self.DeclareVectorInputPort("wheel_acceleration_command", N_VSCMG)
        inputs = {self._rate.ticket(), self._accel.ticket()}
        self.DeclareVectorOutputPort(
            "shaped_command", 2 * N_VSCMG, self._calc, prerequisites_of_calc=inputs
        )
        self.DeclareVectorOutputPort(
            "gimbal_rate_command_applied",
            N_VSCMG,
            lambda context, out: out.SetFromVector(self._shaped(context)[:N_VSCMG]),
            prerequisites_of_calc=inputs,
        )

    def shape(self, gamma_dot: np.ndarray, Omega_dot: np.ndarray) -> np.ndarray:
        """[gamma_dot_c, Omega_dot_c] (8): on Python floats, the values numpy's where and clip
        give (a continuous plant evaluates this at every derivative evaluation)."""
        dz, L, A = self._deadzone, self._rate_limit, self._accel_limit
        rate = [0.0 if abs(g) < dz else g for g in np.asarray(gamma_dot, float).tolist()]
        rate = [clip_float(g, -L, L) * o for g, o in zip(rate, self._on, strict=True)]
        accel = np.asarray(Omega_dot, float).tolist()
        accel = [clip_float(a, -A, A) * o for a, o in zip(accel, self._on, strict=True)]
        return np.array(rate + accel)

    def _shaped(self, context: Context) -> np.ndarray:
        rate, accel = (
            port.Eval(context) if port.HasValue(context) else np.zeros(N_VSCMG)
            for port in (self._rate, self._accel)
        )
        if compiled.ENABLED:
            out = np.empty(2 * N_VSCMG)
            _shape_commands(np.asarray(rate, float), np.asarray(accel, float), self._deadzone,
                            self._rate_limit, self._accel_limit, self._on_array, out)  # fmt: skip
            return out
        return self.shape(rate, accel)

    def _calc(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(self._shaped(context))


@kernel
def _shape_commands(gamma_dot, Omega_dot, dz, L, A, on, out):
    """VscmgCommandShaper.shape's arithmetic into out (8), compiled: the deadzone, then
    clip_float as Python's max and min take their arguments (the first kept unless the other
    is strictly beyond it: NaN stays NaN), times the unit's flag."""
    for i in range(len(on)):
        g = gamma_dot[i]
        if abs(g) < dz:
            g = 0.0
        g = -L if -L > g else g
        out[i] = (L if L < g else g) * on[i]
        a = Omega_dot[i]
        a = -A if -A > a else a
        out[len(on) + i] = (A if A < a else a) * on[i]


def make_vscmg_servo(model: PlatformModel, gains: ServoGains | None = None) -> LinearSystem:
    """The servo loops as one LinearSystem: input [shaped command (8), plant state], state
    [gamma_ref (4), Omega_ref (4)], output the plant's actuation vector (gimbal and wheel motor
    torques in actuator order). Discrete at the plant's step, or continuous."""
    plant, p = model.plant, model.parameters
    gains = gains or ServoGains()
    n_x = plant.num_positions() + plant.num_velocities()
    n_q, n_u = plant.num_positions(), plant.num_actuators()
    w_b = 2.0 * np.pi * gains.gimbal_bandwidth_hz
    k_w = 2.0 * np.pi * gains.wheel_bandwidth_hz
    kp, kd = w_b**2, 2.0 * gains.gimbal_damping * w_b
    m = 2 * N_VSCMG
    C = np.zeros((n_u, m))
    D = np.zeros((n_u, m + n_x))
    for i in range(N_VSCMG):
        g = plant.GetJointActuatorByName(model.gimbal_joints[i].name()).input_start()
        w = plant.GetJointActuatorByName(model.wheel_joints[i].name()).input_start()
        gj, wj = model.gimbal_joints[i], model.wheel_joints[i]
        C[g, i] = p.I_cg[i] * kp
        D[g, i] = p.I_cg[i] * kd
        D[g, m + gj.position_start()] = -p.I_cg[i] * kp
        D[g, m + n_q + gj.velocity_start()] = -p.I_cg[i] * kd
        C[w, N_VSCMG + i] = p.I_ws[i] * k_w
        D[w, N_VSCMG + i] = p.I_ws[i]
        D[w, m + n_q + wj.velocity_start()] = -p.I_ws[i] * k_w
    B = np.hstack((np.eye(m), np.zeros((m, n_x))))
    h = plant.time_step()
    if h > 0.0:
        return LinearSystem(np.eye(m), h * B, C, D, time_period=h)
    return LinearSystem(np.zeros((m, m)), B, C, D)


@dc.dataclass(frozen=True)
class BalanceDriveGains:
    """The balance slides' drive: the commanded position is approached at
    k_approach (d_cmd - d_ref) [1/s], limited to the slide's speed, and each slide is a PID
    position loop on the reference d_ref with poles at -a and omega_n, zeta (not in the seed;
    a lead-screw drive is stiff: the integral holds the load of gravity along the slide)."""

    k_approach: float = 2.0
    bandwidth_hz: float = 10.0
    damping: float = 0.7
    integral_pole: float = 10.0


def add_balance_drive(
    builder: DiagramBuilder,
    model: PlatformModel,
    plant_state: OutputPort,
    d_0=(0.0, 0.0, 0.0),
    g_S_0=(0.0, 0.0, 0.0),
    gains: BalanceDriveGains | None = None,
) -> tuple[InputPort, OutputPort]:
    """The balance slides' drive as Drake library systems in ``builder``: (the command input,
    d_cmd (3) [m] from home; the actuation output, the plant's actuation vector with the
    slides' forces in their actuators' rows and zeros elsewhere).

    d_ref' = sat(k_approach (d_cmd - d_ref), +-balance_speed_limit) (a LinearSystem
    integrator behind a Saturation), and per slide, with e' = d_ref - d,
    F = m_b (k_p (d_ref - d) + k_i e + k_d (d_ref' - d')), the PID whose closed loop has the
    poles -a and omega_n, zeta. Discrete at the plant's step, or continuous. The default
    state starts the slides at rest at ``d_0`` under the gravity ``g_S_0`` (in S): d_ref =
    d_0 and each integral e = -(g_S_0 . axis) / k_i, what holds a slide's load still."""
    plant, p = model.plant, model.parameters
    gains = gains or BalanceDriveGains()
    n_q, n_x, n_u = (
        plant.num_positions(),
        plant.num_positions() + plant.num_velocities(),
        (plant.num_actuators()),
    )
    w, z, a = 2.0 * np.pi * gains.bandwidth_hz, gains.damping, gains.integral_pole
    k_p, k_i, k_d = w**2 + 2.0 * z * w * a, a * w**2, 2.0 * z * w + a
    h = plant.time_step()
    I3, O3 = np.eye(3), np.zeros((3, 3))

    def linear(A, B, C, D):
        if h > 0.0:
            return LinearSystem(np.eye(len(A)) + h * A, h * B, C, D, time_period=h)
        return LinearSystem(A, B, C, D)

    d_ref = builder.AddNamedSystem("balance_reference", linear(O3, I3, I3, O3))
    d_ref.configure_default_state(np.asarray(d_0, float))
    command = builder.AddNamedSystem("balance_command", Multiplexer([3, 3]))
    approach = builder.AddNamedSystem(
        "balance_approach", MatrixGain(gains.k_approach * np.hstack((I3, -I3)))
    )
    v_max = p.balance_speed_limit * np.ones(3)
    speed = builder.AddNamedSystem("balance_speed_limit", Saturation(-v_max, v_max))
    builder.Connect(d_ref.get_output_port(), command.get_input_port(1))
    builder.Connect(command.get_output_port(), approach.get_input_port())
    builder.Connect(approach.get_output_port(), speed.get_input_port())
    builder.Connect(speed.get_output_port(), d_ref.get_input_port())

    # The PID: input [d_ref (3), d_ref' (3), x], state e (3), output the actuation vector.
    S_q = np.zeros((3, n_x))
    S_v = np.zeros((3, n_x))
    rows = np.zeros((n_u, 3))
    for i, joint in enumerate(model.balance_joints):
        S_q[i, joint.position_start()] = 1.0
        S_v[i, n_q + joint.velocity_start()] = 1.0
        rows[plant.GetJointActuatorByName(joint.name()).input_start(), i] = p.balance_mass
    B = np.hstack((I3, O3, -S_q))
    C = rows @ (k_i * I3)
    D = rows @ np.hstack((k_p * I3, k_d * I3, -k_p * S_q - k_d * S_v))
    pid = builder.AddNamedSystem("balance_pid", linear(O3, B, C, D))
    pid.configure_default_state(-np.asarray(g_S_0, float) / k_i)
    pid_inputs = builder.AddNamedSystem("balance_pid_inputs", Multiplexer([3, 3, n_x]))
    builder.Connect(d_ref.get_output_port(), pid_inputs.get_input_port(0))
    builder.Connect(speed.get_output_port(), pid_inputs.get_input_port(1))
    builder.Connect(plant_state, pid_inputs.get_input_port(2))
    builder.Connect(pid_inputs.get_output_port(), pid.get_input_port())
    return command.get_input_port(0), pid.get_output_port()
