"""Automatic mass balancing of the upper stage (beyond the seed: its §7.1 item 10.1 proposes
automating the manual balancing done before each experiment).

The procedure, on the on-board computer at 100 Hz, per iteration:

1. *capture*: a PID law on the attitude (its error limited to ``slew_limit_deg``, which
   limits the slew rate and so the momentum a manoeuvre takes), through the wheels'
   accelerations, brings the stage to a hold attitude tilted by ``tilt_deg`` (roll +tilt
   first, then whichever of roll +-tilt, pitch +-tilt other than the last is nearest to where
   the release left the stage: the offset along a gravity direction that does not change is
   unobservable, so the holds must differ) while the balance slides reach their command. The
   rate gyros' bias comes from the stage's hold: over the samples since the stage last came
   within ``capture_tolerance_deg`` of the hold attitude (at least ``bias_s`` seconds of them),
   the mean gyro rate less the mean rate of the IMU's attitude over the same span (the
   rotation between its first and last attitude over the span's length), so that what the
   stage still turns while held does not pass into the bias. That estimate is the bias at
   the span's middle; from the second capture on, the change since the last one gives the
   bias's drift (linear in time), and the release subtracts the bias extrapolated along it.
   The release starts once the mean turn rate is below ``capture_rate_tolerance_deg_s``.
   The PID's integral stops while the error is limited (no wind-up during the slews);
2. *release*: the wheels are held (no acceleration command: their momentum is constant in
   S), the stage turns freely under gravity, and each ``window_s`` of the motion (the IMU's
   attitude, the gyros' rates less their bias, the wheels' momentum from the encoders and
   Hall sensors) adds a window to the least squares of :mod:`dqdrake.platform.balancing.cm_offset`;
   the release ends after ``release_s`` or once the stage has turned ``max_deviation_deg``
   away from the hold attitude;
3. the offset r_hat is solved for from every release's windows so far (the earlier ones
   shifted by the slides' moves since: :meth:`OffsetNormalEquations.shift`), with the prior
   r ~ N(0, prior_offset_um^2) on the initial offset, and the slides are commanded to cancel
   it: d <- d - (m_s / m_b) r_hat, clipped to the travel (the status output counts the
   slides a correction left at their end stop: the offset they leave is beyond the masses'
   reach).

Every second the stage is held, the wheels take up the offset's gravity torque (m_s g |r|,
0.035 N m at 27 um): the first iterations must be short, and the initial offset is bounded
by the wheels' momentum (about 1.5 N m s each at the 3500 rpm limit).

After the last iteration the stage is held level. (No ``from __future__ import
annotations`` here: ``yaml_load_typed`` reads the real types.)
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import BasicVector, Context, EventStatus

from dqdrake.algebra import euler321_to_quat, quat_conj, quat_mul
from dqdrake.config import ConfigError
from dqdrake.platform.balancing.cm_offset import (
    OffsetNormalEquations,
    modulating_weights,
    window_terms,
)
from dqdrake.platform.parameters import PlatformParameters, vscmg_axes_at
from dqdrake.systems.lean_leaf_system import LeanLeafSystem
from dqdrake.units import DEG

CAPTURE, RELEASE, DONE = 0.0, 1.0, 2.0
PERIOD = 0.01  # the on-board cycle [s]


@dc.dataclass
class BalancingProcedure:
    """The balancing procedure's settings: iterations, the hold tilt [deg], the longest
    release [s], the largest turn from the hold attitude before a release ends [deg], the
    least-squares window [s], the shortest and longest capture [s], the gyro-bias averaging
    time of a capture (the shortest hold the bias is averaged over) [s], the capture's attitude
    tolerance [deg] and the tolerance on the stage's mean turn rate over that hold [deg/s],
    the hold loop's bandwidth omega [rad/s], damping zeta and integral pole a [rad/s] (the
    PID's closed loop has the poles -a and omega, zeta about each axis: the integral holds the
    offset's gravity torque), the largest attitude error it acts on [deg], the prior sigma of
    the initial offset per axis [um], the hold yaw [deg], the VSCMG units whose wheels hold
    the stage, and the start time [s]."""

    iterations: int = 4
    tilt_deg: float = 10.0
    release_s: float = 30.0
    max_deviation_deg: float = 10.0
    window_s: float = 4.0
    capture_min_s: float = 8.0
    capture_max_s: float = 60.0
    bias_s: float = 3.0
    capture_tolerance_deg: float = 0.3
    capture_rate_tolerance_deg_s: float = 0.03
    hold_bandwidth: float = 0.5
    hold_damping: float = 1.0
    hold_integral_pole: float = 0.5
    slew_limit_deg: float = 3.0
    prior_offset_um: float = 100.0
    yaw_deg: float = 0.0
    operational: np.ndarray = dc.field(default_factory=lambda: np.ones(4))
    start: float = 0.0

    def check(self, path: str = "balancing") -> None:
        """Shapes and ranges; the ConfigError names the field."""
        if not (isinstance(self.iterations, int) and self.iterations >= 1):
            raise ConfigError(
                f"{path}.iterations must be a positive integer, got {self.iterations}"
            )
        for name in ("tilt_deg", "release_s", "max_deviation_deg", "window_s", "capture_min_s",
                     "capture_max_s", "bias_s", "capture_tolerance_deg",
                     "capture_rate_tolerance_deg_s", "hold_bandwidth", "hold_damping",
                     "hold_integral_pole", "slew_limit_deg", "prior_offset_um"):  # fmt: skip
            if not getattr(self, name) > 0.0:
                raise ConfigError(f"{path}.{name} must be positive, got {getattr(self, name)}")
        if not self.tilt_deg < 30.0:
            raise ConfigError(f"{path}.tilt_deg must be below 30 deg, got {self.tilt_deg}")
        if not self.window_s <= self.release_s:
            raise ConfigError(f"{path}.window_s must be at most release_s")
        if not self.bias_s <= self.capture_min_s <= self.capture_max_s:
            raise ConfigError(f"{path}: need bias_s <= capture_min_s <= capture_max_s")
        self.operational = np.asarray(self.operational, float)
        if self.operational.shape != (4,) or not np.all(np.isin(self.operational, (0.0, 1.0))):
            raise ConfigError(f"{path}.operational must be four 0/1 flags")
        if not self.start >= 0.0:
            raise ConfigError(f"{path}.start must be non-negative")


def _angle(q_a: np.ndarray, q_b: np.ndarray) -> float:
    """The angle of the rotation between two attitudes [rad]."""
    return 2.0 * float(np.arcsin(min(np.linalg.norm(quat_mul(quat_conj(q_a), q_b)[1:]), 1.0)))


def _turn(q_a: np.ndarray, q_b: np.ndarray) -> np.ndarray:
    """2 vec(q_a* q_b) on the shorter way round: the rotation vector from attitude q_a to q_b
    in q_a's body frame, to first order in its angle [rad]."""
    q_e = quat_mul(quat_conj(q_a), q_b)
    return 2.0 * np.sign(q_e[0] or 1.0) * q_e[1:]


# The state vector's parts.
_PARTS = {"phase": 1, "iteration": 1, "phase_start": 1, "sample": 1,
          "A": 9, "y": 3, "normal": OffsetNormalEquations.SIZE, "d_cmd": 3, "r_hat": 3,
          "three_sigma": 3, "Omega_dot_cmd": 4, "bias": 3, "bias_sum": 3, "bias_count": 1,
          "bias_q_start": 4, "bias_t_start": 1, "bias_time": 1, "drift": 3, "bias_valid": 1,
          "arrive": 1, "integral": 3, "hold": 1, "prior_mean": 3, "clipped": 1}  # fmt: skip
_AT = {}
_next = 0
for _name, _size in _PARTS.items():
    _AT[_name] = slice(_next, _next + _size)
    _next += _size
_SIZE = _next


class MassBalancer(LeanLeafSystem):
    """The balancing procedure (module docstring) as the on-board computer's one system.

    .. pydrake_system::

        name: MassBalancer
        input_ports:
        - imu_attitude_measurement
        - imu_angular_velocity_measurement
        - gyro_measurement
        - gamma_measurement
        - Omega_measurement
        output_ports:
        - wheel_acceleration_command
        - balance_mass_command
        - offset_estimate
        - offset_three_sigma
        - gyro_bias_estimate
        - balancing_status

    Inputs are the station's raw ``[k, z]`` measurement ports (the IMU's q_SI and rate, the
    rate gyros' omega_m, the encoders' gamma, the Hall sensors' Omega); the hold law damps
    with the IMU's rate (the AHRS unit's, free of the gyros' bias), the least squares use the
    less noisy gyros less their bias. Outputs, all read from the state
    (updated once per 100 Hz cycle): the wheel accelerations [rad/s^2] (4), the slides'
    commanded displacements [m] (3), the latest r_hat^S_s/CR [m] and its 3 sigma [m] (3
    each), the gyro bias [rad/s] (3) at the middle of the last hold (a release subtracts it
    extrapolated along the drift), and [phase (0 capture, 1 release, 2 done), iterations
    done, windows of the current release, slides the last correction left at their travel]
    (4).
    """

    def __init__(
        self,
        procedure: BalancingProcedure | None = None,
        parameters: PlatformParameters | None = None,
    ) -> None:
        super().__init__()
        b = procedure or BalancingProcedure()
        p = parameters or PlatformParameters()
        if not p.has_balance_masses:
            raise ValueError("balancing needs balance masses (platform.balance_mass > 0)")
        self._b, self._p = b, p
        self._axes = p.vscmg_axes()
        self._n = round(b.window_s / PERIOD) + 1
        self._phi, self._phi_dot = modulating_weights(self._n, PERIOD)
        I_S = np.diag(p.upper_stage_inertia(np.zeros(4)))
        w, z, a = b.hold_bandwidth, b.hold_damping, b.hold_integral_pole
        self._K_p = I_S * (w**2 + 2.0 * z * w * a)
        self._K_i = I_S * a * w**2
        self._K_d = I_S * (2.0 * z * w + a)
        tilt, yaw = b.tilt_deg * DEG, b.yaw_deg * DEG
        self._holds = tuple(euler321_to_quat(yaw, *angles) for angles in
                            ((0.0, tilt), (tilt, 0.0), (0.0, -tilt), (-tilt, 0.0)))  # fmt: skip
        self._level = euler321_to_quat(yaw, 0.0, 0.0)
        self._q = self.DeclareVectorInputPort("imu_attitude_measurement", 5)
        self._w_imu = self.DeclareVectorInputPort("imu_angular_velocity_measurement", 4)
        self._w = self.DeclareVectorInputPort("gyro_measurement", 4)
        self._gamma = self.DeclareVectorInputPort("gamma_measurement", 5)
        self._Omega = self.DeclareVectorInputPort("Omega_measurement", 5)
        x0 = np.zeros(_SIZE)
        x0[_AT["phase_start"]] = b.start
        x0[_AT["arrive"]] = b.start
        state = self.DeclareDiscreteState(x0)
        self.DeclarePeriodicUnrestrictedUpdateEvent(PERIOD, b.start, self._update)
        self.DeclareForcedUnrestrictedUpdateEvent(self._update)  # a test steps it alone
        for name, part, size in (
            ("wheel_acceleration_command", "Omega_dot_cmd", 4),
            ("balance_mass_command", "d_cmd", 3),
            ("offset_estimate", "r_hat", 3),
            ("offset_three_sigma", "three_sigma", 3),
            ("gyro_bias_estimate", "bias", 3),
        ):
            self.DeclareVectorOutputPort(
                name, size, lambda c, out, part=part: out.SetFromVector(self._part(c, part)),
                prerequisites_of_calc={self.discrete_state_ticket(state)},
            )  # fmt: skip
        self.DeclareVectorOutputPort(
            "balancing_status", 4, self._calc_status,
            prerequisites_of_calc={self.discrete_state_ticket(state)},
        )  # fmt: skip

    @staticmethod
    def _part(context: Context, part: str) -> np.ndarray:
        return context.get_discrete_state_vector().value()[_AT[part]]

    def _calc_status(self, context: Context, out: BasicVector) -> None:
        x = context.get_discrete_state_vector().value()
        windows = OffsetNormalEquations(x[_AT["normal"]]).windows
        out.SetFromVector(
            [x[_AT["phase"]][0], x[_AT["iteration"]][0], windows, x[_AT["clipped"]][0]]
        )

    def _hold(self, x, q_SI, omega, q_hold, A_s) -> np.ndarray:
        """Wheel accelerations for the PID torque toward q_hold (tau = -A_s I_ws Omega_dot);
        advances the integral of the attitude error 2 q_e (vector part) by one cycle."""
        e = _turn(q_hold, q_SI)
        limit = self._b.slew_limit_deg * DEG
        if np.linalg.norm(e) > limit:
            e *= limit / np.linalg.norm(e)
        else:
            x[_AT["integral"]] += e * PERIOD
        tau = -self._K_p * e - self._K_i * x[_AT["integral"]] - self._K_d * omega
        W = -(A_s * (self._p.I_ws * self._b.operational))
        return self._b.operational * (W.T @ np.linalg.solve(W @ W.T, tau))

    def _update(self, context: Context, state) -> EventStatus:
        b, p = self._b, self._p
        x = context.get_discrete_state_vector().value().copy()
        t = context.get_time()
        q_SI = self._q.Eval(context)[1:]
        q_SI = q_SI / np.linalg.norm(q_SI)
        omega_m = self._w.Eval(context)[1:]
        gamma = self._gamma.Eval(context)[1:]
        _, A_s, _ = vscmg_axes_at(self._axes, gamma)
        phase, elapsed = x[_AT["phase"]][0], t - x[_AT["phase_start"]][0]
        omega = self._corrected_rate(x, omega_m, t)
        omega_imu = self._w_imu.Eval(context)[1:]
        hold = int(x[_AT["hold"]][0])

        if phase == CAPTURE:
            q_hold = self._holds[hold]
            x[_AT["Omega_dot_cmd"]] = self._hold(x, q_SI, omega_imu, q_hold, A_s)
            held_bias = self._accumulate_hold(x, t, q_SI, omega_m, q_hold)
            still = held_bias is not None and held_bias[1] <= b.capture_rate_tolerance_deg_s * DEG
            ready = elapsed >= b.capture_min_s - 1e-9 and t >= x[_AT["arrive"]][0]
            if (ready and still) or elapsed >= b.capture_max_s - 1e-9:
                if held_bias is not None:
                    self._new_bias(x, held_bias[0], held_bias[2])
                x[_AT["bias_sum"]], x[_AT["bias_count"]] = 0.0, 0.0
                x[_AT["Omega_dot_cmd"]] = 0.0
                self._start(x, RELEASE, t)
        elif phase == RELEASE:
            k = int(x[_AT["sample"]][0])
            h_S = A_s @ (p.I_ws * self._Omega.Eval(context)[1:])
            dA, dy = window_terms(self._phi[k], self._phi_dot[k], q_SI, omega, h_S,
                                  p.upper_stage_inertia(gamma), p.m_s, p.g)  # fmt: skip
            x[_AT["A"]] += dA.reshape(-1) * PERIOD
            x[_AT["y"]] += dy * PERIOD
            x[_AT["sample"]] = k + 1
            if k + 1 == self._n:
                normal = OffsetNormalEquations(x[_AT["normal"]])
                normal.add(x[_AT["A"]].reshape(3, 3), x[_AT["y"]])
                x[_AT["normal"]] = normal.pack()
                x[_AT["A"]], x[_AT["y"]], x[_AT["sample"]] = 0.0, 0.0, 0.0
            turned = _angle(self._holds[hold], q_SI) > b.max_deviation_deg * DEG
            if turned or elapsed >= b.release_s - 1e-9:
                x[_AT["A"]], x[_AT["y"]], x[_AT["sample"]] = 0.0, 0.0, 0.0
                self._estimate(x, t)
                x[_AT["hold"]] = self._next_hold(hold, q_SI)
        else:
            x[_AT["Omega_dot_cmd"]] = self._hold(x, q_SI, omega_imu, self._level, A_s)
        state.get_mutable_discrete_state().get_mutable_vector().SetFromVector(x)
        return EventStatus.Succeeded()

    @staticmethod
    def _corrected_rate(x: np.ndarray, omega_m: np.ndarray, t: float) -> np.ndarray:
        """The gyros' rate less their bias extrapolated along its drift to t."""
        return omega_m - x[_AT["bias"]] - x[_AT["drift"]] * (t - x[_AT["bias_time"]][0])

    @staticmethod
    def _new_bias(x: np.ndarray, bias: np.ndarray, t_mid: float) -> None:
        """The bias at t_mid (the middle of its hold), and from the second one on the drift
        since the last."""
        if x[_AT["bias_valid"]][0]:
            x[_AT["drift"]] = (bias - x[_AT["bias"]]) / (t_mid - x[_AT["bias_time"]][0])
        x[_AT["bias"]], x[_AT["bias_time"]], x[_AT["bias_valid"]] = bias, t_mid, 1.0

    def _accumulate_hold(
        self, x, t, q_SI, omega_m, q_hold
    ) -> tuple[np.ndarray, float, float] | None:
        """Adds this cycle to the span the stage has been held within the capture tolerance
        (restarting it when the stage is outside); once the span holds ``bias_s`` seconds,
        (the gyro bias: mean omega_m less the mean turn rate theta / T from the IMU attitude,
        that rate's norm, the span's middle time)."""
        if _angle(q_hold, q_SI) > self._b.capture_tolerance_deg * DEG:
            x[_AT["bias_sum"]], x[_AT["bias_count"]] = 0.0, 0.0
            return None
        count = x[_AT["bias_count"]][0]
        if count == 0.0:
            x[_AT["bias_q_start"]], x[_AT["bias_t_start"]] = q_SI, t
        else:
            x[_AT["bias_sum"]] += omega_m
        x[_AT["bias_count"]] = count + 1.0
        if count * PERIOD < self._b.bias_s - 1e-9:
            return None
        turn_rate = _turn(x[_AT["bias_q_start"]], q_SI) / (count * PERIOD)
        t_mid = 0.5 * (x[_AT["bias_t_start"]][0] + t)
        return x[_AT["bias_sum"]] / count - turn_rate, float(np.linalg.norm(turn_rate)), t_mid

    def _next_hold(self, hold: int, q_SI: np.ndarray) -> int:
        """The hold attitude other than ``hold`` nearest to q_SI."""
        turns = [_angle(q, q_SI) for q in self._holds]
        turns[hold] = np.inf
        return int(np.argmin(turns))

    def _start(self, x: np.ndarray, phase: float, t: float) -> None:
        x[_AT["phase"]], x[_AT["phase_start"]] = phase, t

    def _estimate(self, x: np.ndarray, t: float) -> None:
        """Solve for r_hat from the releases so far, command the slides against it, shift the
        normal equations and the prior by the move, start the next iteration."""
        b, p = self._b, self._p
        normal = OffsetNormalEquations(x[_AT["normal"]])
        try:
            estimate = normal.solve(x[_AT["prior_mean"]], b.prior_offset_um * 1e-6)
        except ValueError:
            estimate = None
        if estimate is not None:
            x[_AT["r_hat"]], x[_AT["three_sigma"]] = estimate.r_hat, estimate.three_sigma
            d_old = x[_AT["d_cmd"]].copy()
            d_wanted = d_old - p.m_s / p.balance_mass * estimate.r_hat
            d_new = np.clip(d_wanted, -p.balance_travel, p.balance_travel)
            x[_AT["clipped"]] = np.count_nonzero(d_new != d_wanted)
            x[_AT["d_cmd"]] = d_new
            x[_AT["arrive"]] = t + np.max(np.abs(d_new - d_old)) / p.balance_speed_limit + 1.0
            delta = p.balance_mass * (d_new - d_old) / p.m_s
            normal.shift(delta)
            x[_AT["normal"]] = normal.pack()
            x[_AT["prior_mean"]] += delta
        x[_AT["iteration"]] += 1.0
        self._start(x, DONE if x[_AT["iteration"]][0] >= b.iterations else CAPTURE, t)
