"""The reference motions of the platform experiments (seed §6.7.1-§6.7.4), with analytic
rates and accelerations, as one LeafSystem (split into its signals by a Demultiplexer).

A profile gives, at time t, the desired 3-2-1 angles [psi, theta, phi] of D relative to I with
their first and second derivatives, and the desired position r^I_OD/OI with its velocity and
acceleration (K_I down; the platform profiles are planar, z = 0, as §6.6 asks of the
controller's r^I_OD/OI, v^I_D/I and their derivative). The profiles of the experiments,
:class:`EulerSinusoidReference` and :class:`FivePhasePoseReference`, are what a platform
scenario's ``reference`` section holds. (No ``from __future__ import annotations`` here:
``yaml_load_typed`` reads the real types.)
"""

import copy
import dataclasses as dc

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer

import dqdrake.compiled as compiled
from dqdrake.algebra import cross3, dq_from_pose, euler321_to_quat, quat_to_rotation
from dqdrake.algebra.dual_quaternion import dq_from_parent_position
from dqdrake.algebra.quaternion import rotation_rows
from dqdrake.compiled import kernel
from dqdrake.compiled.lapack import gemv
from dqdrake.config import ConfigError, positive, vector
from dqdrake.platform.euler_reference import EulerSinusoid, body_rates
from dqdrake.systems.lean_leaf_system import LeanLeafSystem
from dqdrake.units import DEG

ProfileSample = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def _still(angles, r_I) -> ProfileSample:
    z = np.zeros(3)
    return np.asarray(angles, float), z, z, np.asarray(r_I, float), z, z


@dc.dataclass
class EulerSinusoidReference:
    """§6.7.1 and §6.7.3: the 3-2-1 angles ``hold_deg`` until ``start`` [s], then each angle
    adds amplitude sin(2 pi (t - start) / period) (a zero period: no motion) [deg, s], at the
    fixed position ``r_I`` [m]."""

    amplitude_deg: np.ndarray = dc.field(default_factory=lambda: np.array([30.0, 0.0, 5.0]))
    period: np.ndarray = dc.field(default_factory=lambda: np.array([100.0, 0.0, 50.0]))
    start: float = 0.0
    hold_deg: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    r_I: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))

    def __call__(self, t: float) -> ProfileSample:
        hold = np.asarray(self.hold_deg, float) * DEG
        if t < self.start:
            return _still(hold, self.r_I)
        sinusoid = EulerSinusoid(amplitude=np.asarray(self.amplitude_deg, float) * DEG,
                                 period=np.asarray(self.period, float))  # fmt: skip
        x, dx, ddx = sinusoid.angles(t - self.start)
        z = np.zeros(3)
        return hold + x, dx, ddx, np.asarray(self.r_I, float), z, z

    def check(self, path: str = "reference") -> None:
        """Raise ConfigError naming ``<path>.<field>``; arrays become numpy."""
        for name in ("amplitude_deg", "period", "hold_deg", "r_I"):
            setattr(self, name, vector(getattr(self, name), 3, f"{path}.{name}"))
        if np.any(self.period < 0.0):
            raise ConfigError(f"{path}.period must be non-negative (0: constant)")


@dc.dataclass(frozen=True)
class SteppedAttitude:
    """The attitude ``base`` changed by the angle increments ``steps[i]``, each applied at a
    constant rate over ``duration`` seconds from ``times[i]`` on (cumulative), at a fixed
    position [rad, s, m]; §6.7.2's target rotations (a zero duration: a jump)."""

    base: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    times: tuple[float, ...] = ()
    steps: tuple[np.ndarray, ...] = ()
    duration: float = 0.0
    r_I: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))

    def __call__(self, t: float) -> ProfileSample:
        angles, rates = np.asarray(self.base, float).copy(), np.zeros(3)
        for t_i, step in zip(self.times, self.steps, strict=True):
            if t >= t_i + self.duration:
                angles = angles + step
            elif t >= t_i:
                angles = angles + step * (t - t_i) / self.duration
                rates = rates + step / self.duration
        z = np.zeros(3)
        return angles, rates, z, np.asarray(self.r_I, float), z, z


@dc.dataclass
class FivePhasePoseReference:
    """§6.7.4 (Fig. 84), durations [s], the circle's centre and radius [m]. Phase 1
    (``filter_only``): the filter converges, the reference holds phase 2's pose; phase 2
    (``hold``): (x, y) = centre + (radius, 0), psi = -90 deg; phase 3 (``arc``): a quarter
    circle of ``radius`` about ``centre`` at constant speed, psi = -pi/2 + 2 pi t / (4 arc), so
    -J_S points to the centre; phase 4 (``line``): a straight line along -J_I at constant
    speed, psi = 0; phase 5 (``final_hold``): hold (x, y) = the line's end."""

    centre: np.ndarray = dc.field(default_factory=lambda: np.array([1.803, 2.151]))
    radius: float = 1.2
    filter_only: float = 20.0
    hold: float = 20.0
    arc: float = 60.0
    line: float = 60.0
    final_hold: float = 20.0

    @property
    def duration(self) -> float:
        return self.filter_only + self.hold + self.arc + self.line + self.final_hold

    def phase_starts(self) -> tuple[float, float, float, float]:
        """The start times of phases 2-5 (running sums of the durations)."""
        t_2 = float(self.filter_only)
        t_3 = t_2 + self.hold
        t_4 = t_3 + self.arc
        return t_2, t_3, t_4, t_4 + self.line

    def __call__(self, t: float) -> ProfileSample:
        x_c, y_c = self.centre
        R = self.radius
        t_arc, t_line, t_final = self.phase_starts()[1:]
        z = np.zeros(3)
        if t < t_arc:
            return _still([-np.pi / 2, 0.0, 0.0], [x_c + R, y_c, 0.0])
        if t < t_line:
            w = np.pi / (2.0 * self.arc)  # 2 pi / 240 for the seed's 60 s
            a = w * (t - t_arc)
            c, s = np.cos(a), np.sin(a)
            return (
                np.array([-np.pi / 2 + a, 0.0, 0.0]),
                np.array([w, 0.0, 0.0]),
                z,
                np.array([x_c + R * c, y_c + R * s, 0.0]),
                np.array([-R * w * s, R * w * c, 0.0]),
                np.array([-R * w**2 * c, -R * w**2 * s, 0.0]),
            )
        if t < t_final:
            speed = R / self.line
            return (
                z,
                z,
                z,
                np.array([x_c, y_c + R - speed * (t - t_line), 0.0]),
                np.array([0.0, -speed, 0.0]),
                z,
            )
        return _still(z, [x_c, y_c, 0.0])

    def check(self, path: str = "reference") -> None:
        """Raise ConfigError naming ``<path>.<field>``; arrays become numpy."""
        self.centre = vector(self.centre, 2, f"{path}.centre")
        for name in ("radius", "arc", "line"):
            positive(getattr(self, name), f"{path}.{name}")
        for name in ("filter_only", "hold", "final_hold"):
            positive(getattr(self, name), f"{path}.{name}", allow_zero=True)


def reference_signals(profile, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q_DI (8), w^D_D/I (6), its derivative (6)) of ``profile`` at t.

    v^D = R_DI v^I and d/dt v^D = R_DI a^I - omega^D x v^D (from dR_DI/dt = -[omega^D]x R_DI).
    """
    angles, rates, accelerations, r_I, v_I, a_I = profile(t)
    q_DI = euler321_to_quat(*angles)
    omega, omega_dot = body_rates(angles, rates, accelerations)
    R_DI = quat_to_rotation(q_DI).T
    v_D = R_DI @ v_I
    w = np.concatenate((omega, v_D))
    w_dot = np.concatenate((omega_dot, R_DI @ a_I - cross3(omega, v_D)))
    return dq_from_pose(q_DI, r_I=r_I), w, w_dot


SIGNALS = {"pose": 8, "dual_velocity": 6, "dual_acceleration": 6}


def signal_vector(profile, t: float) -> np.ndarray:
    """:func:`reference_signals` of ``profile`` at t as one vector (20; the sizes in
    ``SIGNALS``), compiled on the float path."""
    if compiled.ENABLED:
        return _signals_kernel(*(np.asarray(x, dtype=float) for x in profile(t)))
    return np.concatenate(reference_signals(profile, t))


@kernel
def _signals_kernel(angles, rates, accelerations, r_I, v_I, a_I):
    """reference_signals' arithmetic after the profile, compiled (R_DI v by numpy's dgemv)."""
    q0, q1, q2, q3 = euler321_to_quat(angles[0], angles[1], angles[2])
    omega, omega_dot = body_rates(angles, rates, accelerations)
    R_DI = np.array(rotation_rows(q0, q1, q2, q3)).T
    out = np.empty(20)
    out[:8] = np.array(dq_from_parent_position(q0, q1, q2, q3, r_I[0], r_I[1], r_I[2]))
    out[8:11], out[14:17] = omega, omega_dot
    v_D = gemv(1.0, R_DI, v_I, 0.0, out[11:14])
    Ra = gemv(1.0, R_DI, a_I, 0.0, np.empty(3))
    w0, w1, w2 = omega[0], omega[1], omega[2]
    out[17] = Ra[0] - (w1 * v_D[2] - w2 * v_D[1])
    out[18] = Ra[1] - (w2 * v_D[0] - w0 * v_D[2])
    out[19] = Ra[2] - (w0 * v_D[1] - w1 * v_D[0])
    return out


class ReferenceSignals(LeanLeafSystem):
    """A platform profile's reference signals at the context's time, in one output.

    .. pydrake_system::

        name: ReferenceSignals
        output_ports:
        - signals

    ``signals`` is [q_DI (8), w^D_D/I (6), its derivative (6)] (:func:`reference_signals`; the
    sizes in ``SIGNALS``): one Python evaluation per time. ``profile`` is copied."""

    def __init__(self, profile) -> None:
        super().__init__()
        self.profile = copy.deepcopy(profile)
        self.DeclareVectorOutputPort(
            "signals",
            sum(SIGNALS.values()),
            lambda context, out: out.SetFromVector(signal_vector(self.profile, context.get_time())),
            prerequisites_of_calc={self.time_ticket()},
        )


class PlatformReference(Diagram):
    """A platform profile's desired pose and dual velocity, in closed form.

    .. pydrake_system::

        name: PlatformReference
        output_ports:
        - pose
        - dual_velocity
        - dual_acceleration

    ``pose`` q_DI (8), ``dual_velocity`` w^D_D/I = [omega^D, v^D] (6) and
    ``dual_acceleration`` its time derivative (6): the ports of the Chapter 3 references, split
    by a Demultiplexer from :class:`ReferenceSignals` (the profile evaluated once per time).
    ``profile`` is copied: changing the caller's afterwards does not change the system.
    """

    def __init__(self, profile) -> None:
        super().__init__()
        builder = DiagramBuilder()
        signals = builder.AddNamedSystem("signals", ReferenceSignals(profile))
        split = builder.AddNamedSystem("split", Demultiplexer(list(SIGNALS.values())))
        builder.Connect(signals.get_output_port(), split.get_input_port())
        for index, name in enumerate(SIGNALS):
            builder.ExportOutput(split.get_output_port(index), name)
        builder.BuildInto(self)
        self.profile = signals.profile
