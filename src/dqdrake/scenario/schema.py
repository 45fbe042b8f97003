"""Scenario schema: dataclasses loaded from YAML with ``pydrake.common.yaml.yaml_load_typed``.

A scenario file is one :class:`Scenario`. Choices between models are tagged unions, e.g.
``controller: !VelocityFree {kp: 0.2, kd: 0.4, kf: 10.0}``. Angles given in degrees end in
``_deg``; everything else is SI. Quaternions are scalar first; one printed to four decimals (as
the seed prints them: its norm is then within 1e-4 of 1) is normalised; one further than
``UNIT_TOLERANCE`` from unit norm is an error.
"""

import dataclasses as dc
from typing import Optional, Union

import numpy as np

from dqdrake.scenario.fields import (
    ScenarioError,
    validate_header,
)
from dqdrake.scenario.fields import covariance_diagonal as _covariance_diagonal
from dqdrake.scenario.fields import positive as _positive
from dqdrake.scenario.fields import unit_quaternion as _unit_quaternion
from dqdrake.scenario.fields import vector as _vector
from dqdrake.scenario.simulation import (
    Simulation,
)
from dqdrake.scenario.simulation import validate_simulation as _validate_simulation


@dc.dataclass
class RigidBody:
    """Mass [kg] and inertia [kg m^2] about the centre of mass in body axes: a 3x3 matrix, or
    the three principal moments when the body axes are principal."""

    mass: float = 1.0
    inertia: np.ndarray = dc.field(default_factory=lambda: np.eye(3))


@dc.dataclass
class RelativeInitialState:
    """Initial pose and dual velocity of the body B relative to the desired frame D (§3.3.1)."""

    q_BD: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    r_BD_B: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    omega_BD_B: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    v_BD_B: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))


@dc.dataclass
class SinusoidalReference:
    """Desired frame D: q_DI(0), r^I_{D/I}(0) and w^D_{D/I}(t) = A cos(2 pi f t + phase)."""

    q_DI_0: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    r_DI_I_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    omega_amplitude: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    omega_frequency_hz: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    omega_phase_deg: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    v_amplitude: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    v_frequency_hz: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    v_phase_deg: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))


@dc.dataclass
class Ellipse:
    """§3.3.2 relative motion: semi-axes a_e along I_T and b_e along J_T [m], at the target's
    mean motion n."""

    a_e: float = 10.0
    b_e: float = 20.0


@dc.dataclass
class ApproachCircumnavigateDock:
    """§5.3.1: approach along J_T from -start to -radius at speed, one circle of radius in the
    J_T-K_T plane at the mean motion, dock to -dock_end [m, m/s]."""

    start: float = 30.0
    radius: float = 20.0
    speed: float = 0.025
    dock_end: float = 0.0


@dc.dataclass
class TriangleWaveIdentification:
    """§5.3.2: ``v_periods`` zero-mean triangle waves on v_y [m/s] over ``v_segment`` s, then
    ``rounds`` times ``omega_periods`` waves [rad/s] over ``omega_segment`` s on omega_y,
    omega_x and omega_z in turn, about the target frame's origin."""

    v_segment: float = 112.5
    v_amplitude: float = 4.0
    v_periods: int = 1
    omega_segment: float = 112.5
    omega_amplitude: float = 0.5
    omega_periods: int = 5
    rounds: int = 2


@dc.dataclass
class OrbitalReference:
    """Target in a Table 2 orbit (``molniya`` or ``geo``), propagated under gravity (+ J2);
    D starts at q_DT_0, r^T_D/T(0) = r_DT_T_0 and moves relative to T."""

    orbit: str = "molniya"
    j2: bool = True
    q_DT_0: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    r_DT_T_0: np.ndarray = dc.field(default_factory=lambda: np.array([10.0, 0.0, 0.0]))
    relative_motion: Union[  # noqa: UP007
        Ellipse, ApproachCircumnavigateDock, TriangleWaveIdentification
    ] = dc.field(default_factory=Ellipse)


@dc.dataclass
class OrbitalEnvironmentConfig:
    """Eq. (72) on the chaser: each term switchable, f_d = [f_d, tau_d] in body axes [N, N m].

    ``known``: the Chapter 3 controllers cancel these forces (their assumption iii); their
    output is the total dual force and the control is f_c = f^B - (known environment).
    """

    gravity: bool = True
    j2: bool = True
    gravity_gradient: bool = True
    f_d: np.ndarray = dc.field(default_factory=lambda: np.zeros(6))
    known: bool = True


@dc.dataclass
class VelocityFeedback:
    """Theorem 1, Eq. (79)."""

    kp: float = 0.2
    kd: float = 0.4


@dc.dataclass
class VelocityFree:
    """Theorem 2, Eq. (82), with the filter of Remark 3 (A = -kf I, B = kf I, C = kd I)."""

    kp: float = 0.2
    kd: float = 0.4
    kf: float = 1.0
    filter_initial_state: str = "zero"  # or "pose_error": x_p(0) = q_BD(0) (§3.3.2)


@dc.dataclass
class InertiaFree:
    """Theorem 3, Eq. (158) (``adaptive: true``) or Eq. (166) with the true M and f_d.

    Gains are 3x3 matrices or their diagonals (K_i: 7x7 or 7 entries); v_M_0 = initial
    [I11, I12, I13, I22, I23, I33, m] estimate, f_d_0 = initial [f_d, tau_d] estimate.
    ``model_*``: which gravitational terms the law compensates with M_hat.
    """

    adaptive: bool = True
    K_r: np.ndarray = dc.field(default_factory=lambda: np.full(3, 0.1))
    K_q: np.ndarray = dc.field(default_factory=lambda: np.full(3, 0.25))
    K_v: np.ndarray = dc.field(default_factory=lambda: np.full(3, 15.0))
    K_omega: np.ndarray = dc.field(default_factory=lambda: np.full(3, 15.0))
    K_i: np.ndarray = dc.field(default_factory=lambda: np.full(7, 100.0))
    K_f: np.ndarray = dc.field(default_factory=lambda: np.full(3, 0.8))
    K_tau: np.ndarray = dc.field(default_factory=lambda: np.full(3, 0.8))
    v_M_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(7))
    f_d_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(6))
    freeze_adaptation_until: float = 0.0
    adapt_disturbance: bool = True  # false: f_d_hat stays f_d_0 (Proposition 4: f_d known)
    model_gravity: bool = True
    model_j2: bool = True
    model_gravity_gradient: bool = True


@dc.dataclass
class PoseSensorConfig:
    """Attitude and position samples at ``rate_hz`` with AWGN: ``sigma_q`` per quaternion
    component (renormalised), ``sigma_r`` [m] per position component, in ``position_frame``
    coordinates: "parent" (r^I_B/I; the bench, VICON) or "body" (r^B_B/D; §4.7). In a closed
    loop the sensor measures q_BD."""

    rate_hz: float = 10.0
    sigma_q: float = 1e-3
    sigma_r: float = 1.58e-3
    position_frame: str = "parent"


@dc.dataclass
class DqMekfEstimator:
    """A velocity-free DQ-MEKF (§4.4) estimating q_BD and w^B_B/D = -b from the pose sensor's
    q_BD measurements (Eq. 130), for a velocity-feedback controller (§4.7). Covariance
    diagonals: P_tilde_0 (16, Eq. 128), Q (12, Eq. 127), R (8); the initial guess q_BD_0,
    r_BD_B_0 [m], b_omega_0 [rad/s], b_v_0 [m/s] (Table 11)."""

    rate_hz: float = 100.0
    P_tilde_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    Q: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    R: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    q_BD_0: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    r_BD_B_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_omega_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_v_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))


@dc.dataclass
class Branch:
    """One closed loop of a comparison scenario: its own chaser, sensors, estimator and
    controller, sharing the reference (and the sensor noise) with the other branches.
    ``name`` prefixes its logs and metrics."""

    name: str = ""
    controller: Union[VelocityFeedback, VelocityFree, InertiaFree] = dc.field(  # noqa: UP007
        default_factory=VelocityFeedback
    )
    estimator: Optional[DqMekfEstimator] = None  # noqa: UP045


@dc.dataclass
class Scenario:
    name: str = ""
    description: str = ""
    seed: int = 1
    body: RigidBody = dc.field(default_factory=RigidBody)
    initial_state: RelativeInitialState = dc.field(default_factory=RelativeInitialState)
    reference: Union[SinusoidalReference, OrbitalReference] = dc.field(  # noqa: UP007
        default_factory=SinusoidalReference
    )
    environment: Optional[OrbitalEnvironmentConfig] = None  # noqa: UP045
    controller: Union[VelocityFeedback, VelocityFree, InertiaFree] = dc.field(  # noqa: UP007
        default_factory=VelocityFeedback
    )
    pose_sensor: Optional[PoseSensorConfig] = None  # noqa: UP045
    estimator: Optional[DqMekfEstimator] = None  # noqa: UP045
    control_rate_hz: float = 0.0  # > 0: f_c computed at this rate and held (a ZOH)
    control_limit: Optional[np.ndarray] = None  # noqa: UP045
    branches: list[Branch] = dc.field(default_factory=list)
    steady_state_after: float = 0.0
    simulation: Simulation = dc.field(default_factory=Simulation)

    def loops(self) -> list[Branch]:
        """The closed loops: the branches, or one unnamed loop of controller and estimator."""
        return self.branches or [Branch("", self.controller, self.estimator)]


ORBITS = ("molniya", "geo")
FILTER_INITIAL_STATES = ("zero", "pose_error")
CONTROLLER_GAINS = {
    VelocityFeedback: ("kp", "kd"),
    VelocityFree: ("kp", "kd", "kf"),
    InertiaFree: (),
}
INERTIA_FREE_GAINS = (
    ("K_r", 3),
    ("K_q", 3),
    ("K_v", 3),
    ("K_omega", 3),
    ("K_i", 7),
    ("K_f", 3),
    ("K_tau", 3),
)


def validate(scenario: Scenario) -> Scenario:
    """Check every field and return the scenario with arrays as numpy and quaternions unit."""
    from dqdrake.algebra import check_mass_properties

    if not scenario.name:
        raise ScenarioError("name must be a non-empty string")
    body = scenario.body
    _positive(body.mass, "body.mass")
    inertia = np.asarray(body.inertia, dtype=float)
    if inertia.shape == (3,):
        inertia = np.diag(inertia)
    try:
        body.inertia = check_mass_properties(body.mass, inertia, name="body.inertia")
    except ValueError as error:
        raise ScenarioError(str(error)) from None

    s = scenario.initial_state
    s.q_BD = _unit_quaternion(s.q_BD, "initial_state.q_BD")
    s.r_BD_B = _vector(s.r_BD_B, 3, "initial_state.r_BD_B")
    s.omega_BD_B = _vector(s.omega_BD_B, 3, "initial_state.omega_BD_B")
    s.v_BD_B = _vector(s.v_BD_B, 3, "initial_state.v_BD_B")

    r = scenario.reference
    if isinstance(r, OrbitalReference):
        _validate_orbital_reference(r)
    else:
        _validate_sinusoidal_reference(r)
    if scenario.environment is not None:
        scenario.environment.f_d = _vector(scenario.environment.f_d, 6, "environment.f_d")
        if not isinstance(r, OrbitalReference):
            raise ScenarioError("environment needs an orbital reference (!OrbitalReference)")

    names = [b.name for b in scenario.branches]
    for i, branch in enumerate(scenario.branches):
        if not branch.name.isidentifier():
            raise ScenarioError(f"branches[{i}].name must be an identifier, got {branch.name!r}")
        if names.count(branch.name) > 1:
            raise ScenarioError(f"branches[{i}].name {branch.name!r} is used twice")
    if scenario.pose_sensor is not None:
        _validate_pose_sensor(scenario.pose_sensor, "pose_sensor")
    for i, loop in enumerate(scenario.loops()):
        where = f"branches[{i}]." if scenario.branches else ""
        _validate_controller(loop.controller, f"{where}controller")
        if loop.estimator is not None:
            _validate_estimator(loop.estimator, f"{where}estimator")
            if scenario.pose_sensor is None:
                raise ScenarioError(f"{where}estimator needs a pose_sensor to feed it")
            if not isinstance(loop.controller, VelocityFeedback):
                raise ScenarioError(
                    f"{where}estimator feeds a !VelocityFeedback controller, got "
                    f"!{type(loop.controller).__name__}"
                )
        elif scenario.pose_sensor is not None and not isinstance(loop.controller, VelocityFree):
            raise ScenarioError(
                f"{where}controller !{type(loop.controller).__name__} needs the dual velocity: "
                "with a pose_sensor, give it an estimator (or use !VelocityFree)"
            )
    _positive(scenario.control_rate_hz, "control_rate_hz", allow_zero=True)
    if scenario.control_limit is not None:
        limit = _vector(scenario.control_limit, 6, "control_limit")
        if np.any(limit <= 0.0):
            raise ScenarioError("control_limit must be six positive bounds [f (3) N, tau (3) N m]")
        scenario.control_limit = limit
    _positive(scenario.steady_state_after, "steady_state_after", allow_zero=True)

    _validate_simulation(scenario.simulation)
    if scenario.seed < 0:
        raise ScenarioError(f"seed must be a non-negative integer, got {scenario.seed}")
    return scenario


def _validate_controller(c, where: str) -> None:
    for gain in CONTROLLER_GAINS[type(c)]:
        _positive(getattr(c, gain), f"{where}.{gain}")
    if isinstance(c, InertiaFree):
        _validate_inertia_free(c, where)
    if isinstance(c, VelocityFree) and c.filter_initial_state not in FILTER_INITIAL_STATES:
        raise ScenarioError(
            f"{where}.filter_initial_state must be one of {', '.join(FILTER_INITIAL_STATES)}, "
            f"got {c.filter_initial_state!r}"
        )


POSITION_FRAMES = ("parent", "body")


def _validate_pose_sensor(p: PoseSensorConfig, where: str) -> None:
    _positive(p.rate_hz, f"{where}.rate_hz")
    _positive(p.sigma_q, f"{where}.sigma_q", allow_zero=True)
    _positive(p.sigma_r, f"{where}.sigma_r", allow_zero=True)
    if p.position_frame not in POSITION_FRAMES:
        raise ScenarioError(
            f"{where}.position_frame must be one of {', '.join(POSITION_FRAMES)}, "
            f"got {p.position_frame!r}"
        )


def _validate_estimator(e: DqMekfEstimator, where: str) -> None:
    _positive(e.rate_hz, f"{where}.rate_hz")
    e.P_tilde_0 = _covariance_diagonal(e.P_tilde_0, 16, f"{where}.P_tilde_0")
    e.Q = _covariance_diagonal(e.Q, 12, f"{where}.Q")
    e.R = _covariance_diagonal(e.R, 8, f"{where}.R")
    e.q_BD_0 = _unit_quaternion(e.q_BD_0, f"{where}.q_BD_0")
    for field in ("r_BD_B_0", "b_omega_0", "b_v_0"):
        setattr(e, field, _vector(getattr(e, field), 3, f"{where}.{field}"))


def _validate_sinusoidal_reference(r: SinusoidalReference, where: str = "reference") -> None:
    r.q_DI_0 = _unit_quaternion(r.q_DI_0, f"{where}.q_DI_0")
    for field in (
        "r_DI_I_0",
        "omega_amplitude",
        "omega_frequency_hz",
        "omega_phase_deg",
        "v_amplitude",
        "v_frequency_hz",
        "v_phase_deg",
    ):
        setattr(r, field, _vector(getattr(r, field), 3, f"{where}.{field}"))
    for field in ("omega_frequency_hz", "v_frequency_hz"):
        if np.any(getattr(r, field) < 0.0):
            raise ScenarioError(f"{where}.{field} must be non-negative")


def _validate_orbital_reference(r: OrbitalReference) -> None:
    if r.orbit not in ORBITS:
        raise ScenarioError(f"reference.orbit must be one of {', '.join(ORBITS)}, got {r.orbit!r}")
    r.q_DT_0 = _unit_quaternion(r.q_DT_0, "reference.q_DT_0")
    r.r_DT_T_0 = _vector(r.r_DT_T_0, 3, "reference.r_DT_T_0")
    for field in dc.fields(r.relative_motion):
        _positive(
            getattr(r.relative_motion, field.name),
            f"reference.relative_motion.{field.name}",
            allow_zero=field.name == "dock_end",
        )


def _gain_matrix(value, size: int, field: str) -> np.ndarray:
    K = np.asarray(value, dtype=float)
    if K.shape == (size,):
        K = np.diag(K)
    if K.shape != (size, size):
        raise ScenarioError(
            f"{field} must be {size} diagonal entries or a {size}x{size} matrix, "
            f"got shape {K.shape}"
        )
    if not np.allclose(K, K.T) or np.linalg.eigvalsh(K)[0] <= 0.0:
        raise ScenarioError(f"{field} must be symmetric positive definite")
    return K


def _validate_inertia_free(c: InertiaFree, where: str = "controller") -> None:
    for name, size in INERTIA_FREE_GAINS:
        setattr(c, name, _gain_matrix(getattr(c, name), size, f"{where}.{name}"))
    c.v_M_0 = _vector(c.v_M_0, 7, f"{where}.v_M_0")
    c.f_d_0 = _vector(c.f_d_0, 6, f"{where}.f_d_0")
    _positive(c.freeze_adaptation_until, f"{where}.freeze_adaptation_until", allow_zero=True)


# --- The measurement-only filter test bench (§4.6) ------------------------------------------


@dc.dataclass
class ImuConfig:
    """Rate gyro and accelerometer (§4.6 Table 3): constant biases, white noise per sample.
    c [m/s^2], r_AB_B [m], g_I [m/s^2] (gravitational acceleration in I), the accelerometer's
    bias and noise in units of c."""

    rate_hz: float = 100.0
    c: float = 9.8
    r_AB_B: np.ndarray = dc.field(default_factory=lambda: np.array([0.113, -0.016, -0.089]))
    g_I: np.ndarray = dc.field(default_factory=lambda: np.array([0.0, 0.0, 9.81]))
    gyro_sigma_deg_s: float = 0.027
    gyro_bias_deg_s: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    accel_sigma: float = 1.5e-3
    accel_bias: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))


@dc.dataclass
class InitialEstimate:
    """The filters' common initial estimate (Tables 4 and 8): q_BI, r^I_B/I [m], the gyro bias
    [deg/s], b_v [m/s] and the accelerometer bias (used by ``dq_mekf_imu`` only)."""

    q_BI: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    r_BI_I: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_omega_deg_s: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_v: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_n: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))


@dc.dataclass
class FilterConfig:
    """One filter of the bench. ``kind``: dq_mekf (§4.3-4.4, velocity-free), dq_mekf_imu
    (§4.5), qv_aekf (Appendix A) or sqv_aekf (Appendix B, both velocity-free). ``measurement``:
    attitude_position (Eq. 137, R 7x7) or pose (Eq. 130, R 8x8; the dq_mekf kinds only).

    Covariances are given by their diagonals: ``P_tilde_0`` of [q, b] (16, Eq. 128; 20 for
    dq_mekf_imu, Eq. 154) for the DQ-MEKF kinds, ``P_0`` of the error state (12) for the
    others; ``Q`` (12, Eq. 127; 15, Eq. 153) and ``R``. ``name`` prefixes its metrics.
    """

    name: str = ""
    kind: str = "dq_mekf"
    measurement: str = "attitude_position"
    P_tilde_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    P_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    Q: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    R: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    rate_hz: float = 100.0


@dc.dataclass
class FilterBench:
    """A measurement-only scenario (``kind: filter_bench``): a truth trajectory (a body whose
    dual velocity w^B_B/I(t) is the sinusoidal profile, from q_DI_0, r_DI_I_0), its simulated
    sensors, and several filters fed identical measurements; errors are reported side by side
    after ``settle_time`` [s] (§4.6)."""

    kind: str = "filter_bench"
    name: str = ""
    description: str = ""
    seed: int = 1
    truth: SinusoidalReference = dc.field(default_factory=SinusoidalReference)
    pose_sensor: PoseSensorConfig = dc.field(default_factory=PoseSensorConfig)
    imu: Optional[ImuConfig] = None  # noqa: UP045
    initial_estimate: InitialEstimate = dc.field(default_factory=InitialEstimate)
    filters: list[FilterConfig] = dc.field(default_factory=list)
    settle_time: float = 20.0
    simulation: Simulation = dc.field(default_factory=Simulation)


FILTER_KINDS = {  # kind: (P_tilde_0 or P_0 size, Q size, measurements)
    "dq_mekf": ("P_tilde_0", 16, 12, ("attitude_position", "pose")),
    "dq_mekf_imu": ("P_tilde_0", 20, 15, ("pose",)),
    "qv_aekf": ("P_0", 12, 12, ("attitude_position",)),
    "sqv_aekf": ("P_0", 12, 12, ("attitude_position",)),
}
MEASUREMENT_SIZES = {"attitude_position": 7, "pose": 8}


def validate_bench(bench: FilterBench) -> FilterBench:
    """Check every field of a filter bench; arrays become numpy, quaternions unit."""
    validate_header(bench, "filter_bench")
    _validate_sinusoidal_reference(bench.truth, "truth")
    _validate_pose_sensor(bench.pose_sensor, "pose_sensor")
    if bench.pose_sensor.position_frame != "parent":
        raise ScenarioError("pose_sensor.position_frame must be parent in a filter bench")
    if bench.imu is not None:
        imu = bench.imu
        _positive(imu.rate_hz, "imu.rate_hz")
        _positive(imu.c, "imu.c")
        _positive(imu.gyro_sigma_deg_s, "imu.gyro_sigma_deg_s", allow_zero=True)
        _positive(imu.accel_sigma, "imu.accel_sigma", allow_zero=True)
        for field in ("r_AB_B", "g_I", "gyro_bias_deg_s", "accel_bias"):
            setattr(imu, field, _vector(getattr(imu, field), 3, f"imu.{field}"))
    e = bench.initial_estimate
    e.q_BI = _unit_quaternion(e.q_BI, "initial_estimate.q_BI")
    for field in ("r_BI_I", "b_omega_deg_s", "b_v", "b_n"):
        setattr(e, field, _vector(getattr(e, field), 3, f"initial_estimate.{field}"))
    if not bench.filters:
        raise ScenarioError("filters must list at least one filter")
    names = [f.name for f in bench.filters]
    for i, f in enumerate(bench.filters):
        where = f"filters[{i}]"
        if not f.name.isidentifier():
            raise ScenarioError(f"{where}.name must be a non-empty identifier, got {f.name!r}")
        if names.count(f.name) > 1:
            raise ScenarioError(f"{where}.name {f.name!r} is used by more than one filter")
        if f.kind not in FILTER_KINDS:
            raise ScenarioError(
                f"{where}.kind must be one of {', '.join(FILTER_KINDS)}, got {f.kind!r}"
            )
        p_field, p_size, q_size, measurements = FILTER_KINDS[f.kind]
        if f.measurement not in measurements:
            raise ScenarioError(
                f"{where}.measurement must be one of {', '.join(measurements)} for a {f.kind}, "
                f"got {f.measurement!r}"
            )
        other = "P_0" if p_field == "P_tilde_0" else "P_tilde_0"
        if np.size(getattr(f, other)):
            raise ScenarioError(f"{where}: a {f.kind} takes {p_field}, not {other}")
        setattr(f, p_field, _covariance_diagonal(getattr(f, p_field), p_size, f"{where}.{p_field}"))
        f.Q = _covariance_diagonal(f.Q, q_size, f"{where}.Q")
        f.R = _covariance_diagonal(f.R, MEASUREMENT_SIZES[f.measurement], f"{where}.R")
        _positive(f.rate_hz, f"{where}.rate_hz")
        if f.kind == "dq_mekf_imu" and bench.imu is None:
            raise ScenarioError(f"{where}: a dq_mekf_imu needs the bench's imu")
    _positive(bench.settle_time, "settle_time", allow_zero=True)
    _validate_simulation(bench.simulation)
    return bench
