"""The target in orbit and a desired frame moving relative to it (seed §3.3.2).

The relative motions (:class:`Ellipse`, :class:`ApproachCircumnavigateDock`,
:class:`TriangleWaveIdentification`) and :class:`OrbitalReference` are configurations as well
as models (a scenario's ``reference: !OrbitalReference`` section); this module is loaded by
``yaml_load_typed``, so its annotations are real types.
"""

import dataclasses as dc
import math
from typing import NamedTuple, Protocol, Union

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, Context, ValueProducer

from dqdrake.algebra import (
    dq_from_pose,
    dq_mul,
    dq_normalize,
    dq_translation_in_parent,
    quat_mul,
    six_to_dq,
)
from dqdrake.config import one_of, positive, unit_quaternion, vector
from dqdrake.dynamics.environment import gravity_acceleration, j2_acceleration
from dqdrake.orbit.elements import ORBITS
from dqdrake.orbit.target_frame import (
    desired_dual_acceleration,
    desired_dual_velocity,
    relative_dual_acceleration_in_parent,
    relative_dual_velocity_in_parent,
    target_dual_acceleration,
    target_dual_velocity,
    target_frame_pose,
)
from dqdrake.systems.lean_leaf_system import LeanLeafSystem

Motion = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


class RelativeMotion(Protocol):
    """Motion of D relative to T in T coordinates: (omega, alpha, v, a) of D at time t, for a
    target whose orbit has mean motion n [rad/s]."""

    def motion(self, t: float, n: float) -> Motion: ...


def _check_positive_fields(motion, path: str, allow_zero: tuple[str, ...] = ()) -> None:
    """ConfigError naming ``<path>.<field>`` unless every field of ``motion`` is positive
    (non-negative for those in ``allow_zero``)."""
    for field in dc.fields(motion):
        name = field.name
        positive(getattr(motion, name), f"{path}.{name}", allow_zero=name in allow_zero)


@dc.dataclass
class Ellipse:
    """§3.3.2: omega^T_D/T = [0, 0, n], v^T_D/T = [-a_e n sin nt, b_e n cos nt, 0] at the
    target's mean motion n.

    Started at r^T_D/T(0) = [a_e, 0, 0], D's origin traces the ellipse with semi-axes a_e
    along I_T and b_e along J_T [m].
    """

    a_e: float = 10.0
    b_e: float = 20.0

    def check(self, path: str = "reference.relative_motion") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless both semi-axes are positive."""
        _check_positive_fields(self, path)

    def motion(self, t: float, n: float) -> Motion:
        c, s = math.cos(n * t), math.sin(n * t)
        omega = np.array([0.0, 0.0, n])
        v = np.array([-self.a_e * n * s, self.b_e * n * c, 0.0])
        a = np.array([-self.a_e * n * n * c, -self.b_e * n * n * s, 0.0])
        return omega, np.zeros(3), v, a


@dc.dataclass
class ApproachCircumnavigateDock:
    """§5.3.1's three phases of D relative to T (T coordinates), starting at [0, -start, 0]
    [m, m/s]:

    1. approach along J_T from -start to -radius at ``speed``;
    2. one full circle of ``radius`` in the J_T-K_T plane at the target's mean motion n,
       omega^T_D/T = [-n, 0, 0], D turning with the circle (v = omega x r, so it keeps
       pointing at the target);
    3. docking along J_T from -radius to -dock_end at ``speed``.

    The seed writes phase 2's velocity as [0, -a_e n sin(nt), b_e n cos(nt)]; started where
    phase 1 ends, that sign of v_y would circle a point 40 m from the target, so v_y here has
    the sign that omega = [-n, 0, 0] implies.
    """

    start: float = 30.0
    radius: float = 20.0
    speed: float = 0.025
    dock_end: float = 0.0

    def check(self, path: str = "reference.relative_motion") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is positive
        (``dock_end`` non-negative)."""
        _check_positive_fields(self, path, allow_zero=("dock_end",))

    def phase_ends(self, n: float) -> tuple[float, float, float]:
        """When the approach, the circle and the docking end [s], at mean motion n."""
        t1 = (self.start - self.radius) / self.speed
        t2 = t1 + 2.0 * math.pi / n
        return t1, t2, t2 + (self.radius - self.dock_end) / self.speed

    def motion(self, t: float, n: float) -> Motion:
        t1, t2, t3 = self.phase_ends(n)
        zero = np.zeros(3)
        if t < t1 or (t2 <= t < t3):
            return zero, zero, np.array([0.0, self.speed, 0.0]), zero
        if t1 <= t < t2:
            R = self.radius
            c, s = math.cos(n * (t - t1)), math.sin(n * (t - t1))
            v = np.array([0.0, R * n * s, R * n * c])
            a = np.array([0.0, R * n * n * c, -R * n * n * s])
            return np.array([-n, 0.0, 0.0]), zero, v, a
        return zero, zero, zero, zero


def triangle_wave(t: float, period: float, amplitude: float) -> tuple[float, float]:
    """One period of a zero-mean triangle wave 0 -> A -> -A -> 0 and its slope, at t in
    [0, period); zero outside. Its integral over the period is zero."""
    if not 0.0 <= t < period:
        return 0.0, 0.0
    slope = 4.0 * amplitude / period
    if t < period / 4:
        return slope * t, slope
    if t < 3 * period / 4:
        return amplitude - slope * (t - period / 4), -slope
    return -amplitude + slope * (t - 3 * period / 4), slope


@dc.dataclass
class TriangleWaveIdentification:
    """A §5.3.2 identification manoeuvre of D about T's origin: trains of triangle waves.

    1. ``v_periods`` waves on v_y over ``v_segment`` s (m, from f = m a);
    2. ``rounds`` times, ``omega_periods`` waves over ``omega_segment`` s on omega_y (I22 from
       I omega_dot; I12, I23 from I omega_dot and omega x I omega), then omega_x (I11; I12,
       I13), then omega_z (I33; I13, I23).

    Every wave has zero mean, so D returns to T's pose between segments and every rotation is
    about an axis that D and T share. The seed's Figure 41 is not in its text; this follows
    the structure it describes (Eq. 167's W(t) gains rank in the same order). On a triangle
    wave the regressor entry |v_dot| or |omega_dot| is the constant slope 4 A periods /
    segment; the adaptive law's error decays at about K_i slope^2 / K_d, so a segment
    identifies its entries when K_i slope^2 segment / K_d >> 1. The second round removes the
    bias that the first leaves on the off-diagonal entries: while one axis turns, the orbital
    rate n couples it gyroscopically (omega x I omega ~ n omega) to a diagonal entry not yet
    identified.
    """

    v_segment: float = 112.5
    v_amplitude: float = 4.0
    v_periods: int = 1
    omega_segment: float = 112.5
    omega_amplitude: float = 0.5
    omega_periods: int = 5
    rounds: int = 2

    def check(self, path: str = "reference.relative_motion") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is positive."""
        _check_positive_fields(self, path)

    @property
    def duration(self) -> float:
        return self.v_segment + 3 * self.rounds * self.omega_segment

    def motion(self, t: float, n: float) -> Motion:
        """The waves at time t (they do not depend on the mean motion n)."""
        omega, alpha, v, a = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)
        if 0.0 <= t < self.v_segment:
            period = self.v_segment / self.v_periods
            v[1], a[1] = triangle_wave(t % period, period, self.v_amplitude)
        elif self.v_segment <= t < self.duration:
            k = int((t - self.v_segment) // self.omega_segment)
            period = self.omega_segment / self.omega_periods
            axis = (1, 0, 2)[k % 3]
            omega[axis], alpha[axis] = triangle_wave(
                (t - self.v_segment - k * self.omega_segment) % period,
                period,
                self.omega_amplitude,
            )
        return omega, alpha, v, a


@dc.dataclass
class OrbitalReference:
    """Target in a Table 2 orbit (``molniya`` or ``geo``), propagated under gravity (+ J2);
    D starts at q_DT_0, r^T_D/T(0) = r_DT_T_0 [m] and moves relative to T."""

    orbit: str = "molniya"
    j2: bool = True
    q_DT_0: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    r_DT_T_0: np.ndarray = dc.field(default_factory=lambda: np.array([10.0, 0.0, 0.0]))
    relative_motion: Union[  # noqa: UP007
        Ellipse, ApproachCircumnavigateDock, TriangleWaveIdentification
    ] = dc.field(default_factory=Ellipse)

    def check(self, path: str = "reference") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid (a known
        orbit, q_DT_0 unit, the motion's sizes positive); makes the arrays numpy and q_DT_0
        unit."""
        one_of(self.orbit, ORBITS, f"{path}.orbit")
        self.q_DT_0 = unit_quaternion(self.q_DT_0, f"{path}.q_DT_0")
        self.r_DT_T_0 = vector(self.r_DT_T_0, 3, f"{path}.r_DT_T_0")
        self.relative_motion.check(f"{path}.relative_motion")


class _Frames(NamedTuple):
    r_TI_I: np.ndarray
    v_TI_I: np.ndarray
    a_TI_I: np.ndarray  # gravity (+ J2)
    q_DT: np.ndarray  # normalised
    q_DI: np.ndarray
    w_TI_I: np.ndarray  # w^I_T/I, Eq. (53)
    w_DT_T: np.ndarray  # w^T_D/T
    wdot_DT_T: np.ndarray
    w_DI_D: np.ndarray  # Eq. (86)
    omega_v_DT_T: np.ndarray  # [omega^T_D/T, v^T_D/T] of the relative motion


class TargetReference(LeanLeafSystem):
    """Target translation under gravity (+ J2), the target frame T and the desired frame D.

    .. pydrake_system::

        name: TargetReference
        output_ports:
        - pose
        - dual_velocity
        - dual_acceleration
        - target_pose
        - relative_pose
        - relative_velocity

    Continuous state [r^I_T/I, v^I_T/I, q_TI's attitude (4), q_DT] (18). The attitude
    integrates the real part of Eq. (50) with omega^I_T/I = r x v / |r|^2; q_TI's translation
    is the r state (Eq. 44). Integrating q_TI's dual part as well would carry the translation
    twice, and within a Runge-Kutta step the two copies disagree by ~h^2 |omega|^2 |r| (tens
    of metres for a 2 s step at a Molniya perigee), which the controller turns into
    trial-stage forces that stall the step-size control. q_DT integrates Eq. (50) with the
    relative motion. The constructor takes the initial poses q_TI and q_DT (8 each) and the
    mean motion n [rad/s] that the relative motion is timed by (:meth:`from_config` builds it
    from an :class:`OrbitalReference`).

    ``pose`` is q_DI = q_TI q_DT, ``dual_velocity`` w^D_D/I
    (Eq. 86), ``dual_acceleration`` its derivative (Eq. 87), ``target_pose`` q_TI,
    ``relative_pose`` q_DT and ``relative_velocity`` the commanded [omega^T_D/T, v^T_D/T] (6)
    of the relative motion (the seed's Figures 11, 35 and 41).
    """

    def __init__(
        self,
        r_TI_I: np.ndarray,
        v_TI_I: np.ndarray,
        q_TI: np.ndarray,
        q_DT: np.ndarray,
        relative_motion: RelativeMotion,
        mean_motion: float,
        j2: bool = True,
    ) -> None:
        super().__init__()
        self._motion = relative_motion
        self._j2 = j2
        self._n = float(mean_motion)
        x0 = np.concatenate((r_TI_I, v_TI_I, q_TI[:4], q_DT))
        self.DeclareContinuousState(BasicVector(x0))
        prerequisites = {self.xc_ticket(), self.time_ticket()}
        # Every output and the derivatives share one evaluation of the poses and frames.
        self._poses = self.DeclareCacheEntry(
            "poses",
            ValueProducer(
                allocate=lambda: AbstractValue.Make(None),
                calc=lambda context, value: value.set_value(self._calc_poses(context)),
            ),
            prerequisites_of_calc={self.xc_ticket()},
        )
        self._frames = self.DeclareCacheEntry(
            "frames",
            ValueProducer(
                allocate=lambda: AbstractValue.Make(None),
                calc=lambda context, value: value.set_value(self._calc_frames(context)),
            ),
            prerequisites_of_calc=prerequisites,
        )
        self.DeclareVectorOutputPort(
            "pose", 8, self._calc_pose, prerequisites_of_calc={self.xc_ticket()}
        )
        self.DeclareVectorOutputPort(
            "dual_velocity",
            6,
            lambda context, out: out.SetFromVector(self._frames.Eval(context).w_DI_D),
            prerequisites_of_calc=prerequisites,
        )
        self.DeclareVectorOutputPort(
            "dual_acceleration", 6, self._calc_acceleration, prerequisites_of_calc=prerequisites
        )
        self.DeclareVectorOutputPort(
            "target_pose",
            8,
            lambda context, out: out.SetFromVector(self._poses.Eval(context)[2]),
            prerequisites_of_calc={self.xc_ticket()},
        )
        self.DeclareVectorOutputPort(
            "relative_pose",
            8,
            lambda context, out: out.SetFromVector(self._poses.Eval(context)[3]),
            prerequisites_of_calc={self.xc_ticket()},
        )
        self.DeclareVectorOutputPort(
            "relative_velocity",
            6,
            lambda context, out: out.SetFromVector(self._frames.Eval(context).omega_v_DT_T),
            prerequisites_of_calc=prerequisites,
        )

    @classmethod
    def from_config(cls, config: OrbitalReference) -> "TargetReference":
        """The target and desired frames of a checked :class:`OrbitalReference`: the target
        starts at the orbit's Table 2 state, T as the frame of its position and angular
        momentum (§3.3.2), D at q_DT_0 in T, timed by the orbit's mean motion."""
        elements = ORBITS[config.orbit]
        r, v = elements.to_state()
        return cls(
            r,
            v,
            target_frame_pose(r, v),
            dq_from_pose(config.q_DT_0, r_I=config.r_DT_T_0),
            config.relative_motion,
            elements.mean_motion(),
            j2=config.j2,
        )

    @staticmethod
    def _calc_poses(context: Context):
        """(r_TI_I, v_TI_I, q_TI, q_DT, q_DI): q_TI's attitude from Eq. (50), its translation
        from the r state (Eq. 44)."""
        x = context.get_continuous_state_vector().CopyToVector()
        r, v = x[0:3], x[3:6]
        q_r = x[6:10]
        q_TI = dq_from_pose(q_r / math.sqrt(q_r @ q_r), r_I=r)
        q_DT = dq_normalize(x[10:18])
        return r, v, q_TI, q_DT, dq_mul(q_TI, q_DT)

    def _calc_frames(self, context: Context) -> _Frames:
        r, v, _, q_DT, q_DI = self._poses.Eval(context)
        omega, alpha, v_rel, a_rel = self._motion.motion(context.get_time(), self._n)
        r_DT_T = dq_translation_in_parent(q_DT)
        w_TI_I = target_dual_velocity(r, v)
        w_DT_T = relative_dual_velocity_in_parent(r_DT_T, omega, v_rel)
        return _Frames(
            r_TI_I=r,
            v_TI_I=v,
            a_TI_I=gravity_acceleration(r) + (j2_acceleration(r) if self._j2 else 0.0),
            q_DT=q_DT,
            q_DI=q_DI,
            w_TI_I=w_TI_I,
            w_DT_T=w_DT_T,
            wdot_DT_T=relative_dual_acceleration_in_parent(r_DT_T, omega, v_rel, alpha, a_rel),
            w_DI_D=desired_dual_velocity(q_DI, q_DT, w_TI_I, w_DT_T),
            omega_v_DT_T=np.concatenate((omega, v_rel)),
        )

    def _calc_pose(self, context: Context, output: BasicVector) -> None:
        output.SetFromVector(self._poses.Eval(context)[4])

    def _calc_acceleration(self, context: Context, output: BasicVector) -> None:
        f = self._frames.Eval(context)
        output.SetFromVector(
            desired_dual_acceleration(
                f.q_DI,
                f.q_DT,
                f.w_TI_I,
                f.w_DT_T,
                target_dual_acceleration(f.r_TI_I, f.v_TI_I, f.a_TI_I),
                f.wdot_DT_T,
            )
        )

    def DoCalcTimeDerivatives(self, context: Context, derivatives) -> None:
        x = context.get_continuous_state_vector().CopyToVector()
        f = self._frames.Eval(context)
        xdot = np.concatenate(
            (
                x[3:6],
                f.a_TI_I,
                0.5 * quat_mul(np.array([0.0, *f.w_TI_I[:3]]), x[6:10]),  # Eq. (50), real part
                0.5 * dq_mul(six_to_dq(f.w_DT_T), x[10:18]),  # Eq. (50)
            )
        )
        derivatives.get_mutable_vector().SetFromVector(xdot)
