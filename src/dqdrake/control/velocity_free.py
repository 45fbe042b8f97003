"""The velocity-free pose-tracking controller of Theorem 2 (seed §3.2, Remark 3), with its
filter in continuous time or sampled (zero-order hold), and scalar or 8x8 matrix gains.

:class:`VelocityFree` is its configuration (``controller: !VelocityFree``); this module is
loaded by ``yaml_load_typed``, so its annotations are real types.

Matrix gains (beyond the seed; its §7.1 item 7). Eq. (82) with an 8x8 K_p in place of kp,
f^B = -vec(q_BD* (K_p * (q_BD - 1))^s) - 2 vec(q_BD* z^s) + feedforward, and the filter of
Remark 3 with C = K_d (A = -kf I8, B = kf I8), keep Theorem 2's proof when:

- K_d = K_d^T > 0: the KYP conditions then hold with P = K_d / kf and Q = 2 K_d
  (A^T P + P A = -Q, P B = C^T); the transfer matrix kf K_d / (s + kf) is strictly positive
  real exactly when K_d is symmetric positive definite.
- K_p = K_p^T > 0: V = (q_BD - 1) o (K_p * (q_BD - 1)) + ... is then positive away from
  q_BD = 1, and its derivative 2 (K_p * (q_BD - 1)) o q_BD' = (w^B_B/D)^s o
  (q_BD* (K_p * (q_BD - 1))^s) (Lemma 33, linear in the gain) is cancelled by the law, so
  V' = -2 x_sp o (Q * x_sp) as for a scalar kp.
- The last step, vec(q_BD* (K_p * (q_BD - 1))^s) -> 0 implies q_BD -> +-1 (Eq. 81), needs
  that this vector vanish on unit dual quaternions only at q_BD = +-1. It does when K_p =
  blkdiag(a, K_v, K_pd): no coupling between the real and the dual parts, nor between the
  scalar and the vector part of the real one, with K_pd (4x4) > 0, K_v (3x3) > 0 and
  2 a >= lambda_max(K_v). (The dual part vanishes only at r^B_B/D = 0, since
  [q_r]^L^T K_pd [q_r]^L > 0; then the real part is q0 (K_v - a I) q_v + a q_v - q_v x K_v q_v,
  whose product with q_v gives q0 = a / (a - q_v^T K_v q_v / |q_v|^2), outside (-1, 1) when
  2 a >= lambda_max(K_v). With a smaller a, e.g. K_v = 3 a I, q_r = [-1/2, sqrt(3)/2 n] is an
  equilibrium 120 deg away.) :meth:`VelocityFree.check` checks all of this; kp = k and
  kd = k are K = k I8.
"""

import dataclasses as dc
from typing import Union

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem_
from pydrake.systems.primitives import LinearSystem
from pydrake.systems.scalar_conversion import TemplateSystem

from dqdrake.algebra import dual_inertia_matrix
from dqdrake.config import ConfigError, one_of, positive
from dqdrake.control.laws import (
    velocity_free_dual_force,
    velocity_free_dual_force_any_scalar,
    velocity_free_filter_matrices,
    zoh_velocity_free_filter_matrices,
)
from dqdrake.control.pose_error import PoseError
from dqdrake.systems.lean_leaf_system import LeanLeafSystem_

FILTER_INITIAL_STATES = ("zero", "pose_error")
FILTERS = ("continuous", "zoh")

Gain = Union[list[list[float]], float, int]  # noqa: UP007


@dc.dataclass
class VelocityFree:
    """Theorem 2, Eq. (82), with the filter of Remark 3 (A = -kf I, B = kf I, C = kd I):
    gains kp, kd, kf > 0, and the filter's initial state x_p(0): ``zero`` (§3.3.1) or
    ``pose_error`` (x_p(0) = q_BD(0), so z(0) = 0: §3.3.2).

    ``kp`` and ``kd`` may be 8x8 matrices K_p, K_d (lists of 8 rows; the module docstring
    says what Theorem 2 needs of them). ``filter``: ``continuous`` (the filter integrated
    with the plant, on the held measurements) or ``zoh`` (its exact zero-order-hold
    discretisation at the pose sensor's rate, :func:`zoh_velocity_free_filter_matrices`).
    After validation a matrix gain is an 8x8 numpy array and a scalar one a float."""

    kp: Gain = 0.2
    kd: Gain = 0.4
    kf: float = 1.0
    filter_initial_state: str = "zero"
    filter: str = "continuous"

    def check(self, path: str = "controller") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid; makes
        scalar gains floats and matrix ones 8x8 arrays.

        kp > 0, or K_p: 8x8, symmetric positive definite, blkdiag(a, K_v, K_pd) with
        2 a >= lambda_max(K_v) (the module docstring); kd > 0, or K_d: 8x8 symmetric positive
        definite (C of a strictly positive real kf K_d / (s + kf))."""
        self.kp = self._checked_kp(self.kp, f"{path}.kp")
        kd = self.kd
        self.kd = positive(kd, f"{path}.kd") if np.isscalar(kd) else _matrix(kd, f"{path}.kd")
        positive(self.kf, f"{path}.kf")
        one_of(self.filter_initial_state, FILTER_INITIAL_STATES, f"{path}.filter_initial_state")
        one_of(self.filter, FILTERS, f"{path}.filter")

    @staticmethod
    def _checked_kp(value, field: str) -> float | np.ndarray:
        if np.isscalar(value):
            return positive(value, field)
        K = _matrix(value, field)
        if np.any(K[:4, 4:] != 0.0):
            raise ConfigError(
                f"{field} must not couple the real and dual parts (rows 0-3, columns 4-7 zero): "
                "Theorem 2 then guarantees q_BD -> +-1"
            )
        if np.any(K[0, 1:4] != 0.0):
            raise ConfigError(
                f"{field} must not couple the real part's scalar and vector entries ([0][1..3] "
                "zero): Theorem 2 then guarantees q_BD -> +-1"
            )
        a, lambda_max = K[0, 0], float(np.linalg.eigvalsh(K[1:4, 1:4]).max())
        if not 2.0 * a >= lambda_max:
            raise ConfigError(
                f"{field}[0][0] = {a} must be at least half the largest eigenvalue of "
                f"{field}[1..3][1..3] ({lambda_max:.6g}), else q_BD has other equilibria than "
                "+-1"
            )
        return K


def _matrix(value, field: str) -> np.ndarray:
    """An 8x8 finite, symmetric positive definite matrix."""
    try:
        K = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as error:
        raise ConfigError(f"{field} must be a number or an 8x8 matrix (8 rows of 8)") from error
    if K.shape != (8, 8):
        raise ConfigError(
            f"{field} must be a number or an 8x8 matrix (8 rows of 8), got shape {K.shape}"
        )
    if not np.all(np.isfinite(K)):
        raise ConfigError(f"{field} must be finite")
    if not np.array_equal(K, K.T):
        i, j = np.argwhere(K != K.T)[0]
        raise ConfigError(
            f"{field} must be symmetric: [{i}][{j}] = {K[i, j]} but [{j}][{i}] = {K[j, i]}"
        )
    smallest = float(np.linalg.eigvalsh(K).min())
    if not smallest > 0.0:
        raise ConfigError(
            f"{field} must be positive definite (Theorem 2), its smallest eigenvalue is "
            f"{smallest:.6g}"
        )
    return K


def _as_gain(value) -> float | np.ndarray:
    """A scalar gain as a float, a matrix one as an 8x8 array (:meth:`VelocityFree.check`
    says which ones Theorem 2 takes)."""
    if np.isscalar(value):
        return float(value)
    K = np.asarray(value, dtype=float)
    if K.shape != (8, 8):
        raise ValueError(f"a gain must be a number or an 8x8 matrix, got shape {K.shape}")
    return K


@TemplateSystem.define("VelocityFreePoseTrackingLaw_", T_list=(float, AutoDiffXd))
def VelocityFreePoseTrackingLaw_(T):
    class Impl(LeanLeafSystem_[T]):
        """f^B of Eq. (82) from the pose error and the filter output z.

        .. pydrake_system::

            name: VelocityFreePoseTrackingLaw
            input_ports:
            - pose_error
            - filter_output
            - reference_dual_velocity
            - reference_dual_acceleration
            output_ports:
            - dual_force

        ``pose_error`` q_BD (8), ``filter_output`` z (8), reference w^D_{D/I} and its
        derivative (6 each); ``dual_force`` f^B = [f, tau] (6). Parameters: mass, inertia,
        kp > 0 or an 8x8 K_p (as :meth:`VelocityFree.check` accepts them). Scalar types:
        float (:func:`velocity_free_dual_force`) and AutoDiffXd
        (:func:`velocity_free_dual_force_any_scalar`).
        """

        def _construct(
            self, mass: float, inertia: np.ndarray, kp: float | np.ndarray, converter=None
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            self._mass, self._inertia = mass, inertia
            self._M = dual_inertia_matrix(mass, inertia)
            self._kp = _as_gain(kp)
            self._law = (
                velocity_free_dual_force if T is float else velocity_free_dual_force_any_scalar
            )
            self._q_BD = self.DeclareVectorInputPort("pose_error", 8)
            self._z = self.DeclareVectorInputPort("filter_output", 8)
            self._w_DI = self.DeclareVectorInputPort("reference_dual_velocity", 6)
            self._wdot_DI = self.DeclareVectorInputPort("reference_dual_acceleration", 6)
            self.DeclareVectorOutputPort(
                "dual_force", 6, self._calc, prerequisites_of_calc={self.all_input_ports_ticket()}
            )

        def _construct_copy(self, other, converter=None) -> None:
            Impl._construct(self, other._mass, other._inertia, other._kp, converter=converter)

        def _calc(self, context, output) -> None:
            output.SetFromVector(
                self._law(
                    self._M,
                    self._kp,
                    self._q_BD.Eval(context),
                    self._z.Eval(context),
                    self._w_DI.Eval(context),
                    self._wdot_DI.Eval(context),
                )
            )

    return Impl


VelocityFreePoseTrackingLaw = VelocityFreePoseTrackingLaw_[None]
VelocityFreePoseTrackingLaw.__qualname__ = "VelocityFreePoseTrackingLaw"  # as graphs show it


@TemplateSystem.define("SampledVelocityFreeFilter_", T_list=(float, AutoDiffXd))
def SampledVelocityFreeFilter_(T):
    class Impl(LeanLeafSystem_[T]):
        """The filter of Theorem 2 (Remark 3) sampled every ``period`` with its input held:
        the exact zero-order-hold discretisation of :func:`zoh_velocity_free_filter_matrices`.

        .. pydrake_system::

            name: SampledVelocityFreeFilter
            input_ports:
            - pose_error
            output_ports:
            - filter_output

        At each instant t_k = k ``period`` (from t = 0) the filter samples ``pose_error``
        q_BD[k] (8), outputs z[k] = C_bar x_p[k] + D_bar q_BD[k] (the mean of the continuous
        filter's output over [t_k, t_k + period) under the held q_BD[k]) until the next
        instant, and steps x_p[k+1] = Phi x_p[k] + Gamma q_BD[k]. Its input must show sample
        k at t_k (a sensor's output, not a hold of it, which still shows sample k - 1 at the
        instant). Discrete state [x_p (8), z (8)]: x_p starts at ``x_p_0`` (default 0) and z
        is set from it and the input by an initialization event, so the output is z[0]
        before the t = 0 update. Scalar types: float and AutoDiffXd (the same matrices).
        """

        def _construct(
            self,
            kf: float,
            kd: float | np.ndarray,
            period: float,
            x_p_0: np.ndarray | None = None,
            converter=None,
        ) -> None:
            LeafSystem_[T].__init__(self, converter)
            self._kf, self._kd, self._period = kf, kd, period
            self._Phi, self._Gamma, self._C_bar, self._D_bar = zoh_velocity_free_filter_matrices(
                kf, kd, period
            )
            self._x_p_0 = np.zeros(8) if x_p_0 is None else np.asarray(x_p_0, dtype=float)
            self._q_BD = self.DeclareVectorInputPort("pose_error", 8)
            self._x = self.DeclareDiscreteState(np.concatenate((self._x_p_0, np.zeros(8))))
            self.DeclareInitializationDiscreteUpdateEvent(self._initialize)
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._step)
            self.DeclareForcedDiscreteUpdateEvent(self._step)  # a test steps it alone
            self.DeclareVectorOutputPort(
                "filter_output",
                8,
                lambda context, out: out.SetFromVector(
                    context.get_discrete_state(self._x).CopyToVector()[8:]
                ),
                {self.discrete_state_ticket(self._x)},
            )

        def _construct_copy(self, other, converter=None) -> None:
            Impl._construct(
                self, other._kf, other._kd, other._period, other._x_p_0, converter=converter
            )

        def _initialize(self, context, state) -> None:
            x = context.get_discrete_state(self._x).CopyToVector()
            z = self._C_bar @ x[:8] + self._D_bar @ self._q_BD.Eval(context)
            state.get_mutable_vector(self._x).SetFromVector(np.concatenate((x[:8], z)))

        def _step(self, context, state) -> None:
            x_p = context.get_discrete_state(self._x).CopyToVector()[:8]
            q_BD = self._q_BD.Eval(context)
            z = self._C_bar @ x_p + self._D_bar @ q_BD
            x_next = self._Phi @ x_p + self._Gamma @ q_BD
            state.get_mutable_vector(self._x).SetFromVector(np.concatenate((x_next, z)))

    return Impl


SampledVelocityFreeFilter = SampledVelocityFreeFilter_[None]
SampledVelocityFreeFilter.__qualname__ = "SampledVelocityFreeFilter"  # as graphs show it


class VelocityFreePoseTracker(Diagram):
    """Theorem 2's controller: pose error, the LTI filter of Remark 3, and the law (82).

    .. pydrake_system::

        name: VelocityFreePoseTracker
        input_ports:
        - pose
        - sampled_pose (optional)
        - reference_pose
        - reference_dual_velocity
        - reference_dual_acceleration
        output_ports:
        - dual_force
        - filter_output

    Without ``filter_period`` the filter is Drake's ``LinearSystem`` on the pose error of
    ``pose``, with state x_p (8) starting at ``x_p_0`` (default 0, as in §3.3.1). With it, the
    filter is a :class:`SampledVelocityFreeFilter` of that period on the pose error of
    ``sampled_pose`` (which exists then only: q_BI showing sample k at its instant t_k; the law
    reads ``pose``). kp, kd: numbers or 8x8 matrices (the module docstring).
    """

    def __init__(
        self,
        mass: float,
        inertia: np.ndarray,
        kp: float | np.ndarray,
        kd: float | np.ndarray,
        kf: float,
        x_p_0: np.ndarray | None = None,
        filter_period: float | None = None,
    ) -> None:
        super().__init__()
        builder = DiagramBuilder()
        error = builder.AddNamedSystem("pose_error", PoseError())
        if filter_period is None:
            lti = builder.AddNamedSystem(
                "filter", LinearSystem(*velocity_free_filter_matrices(kf, _as_gain(kd)))
            )
            if x_p_0 is not None:
                lti.configure_default_state(np.asarray(x_p_0, dtype=float))
            builder.Connect(error.get_output_port(), lti.get_input_port())
        else:
            sampled_error = builder.AddNamedSystem("sampled_pose_error", PoseError())
            lti = builder.AddNamedSystem(
                "filter",
                SampledVelocityFreeFilter(kf, _as_gain(kd), filter_period, x_p_0),
            )
            builder.Connect(sampled_error.get_output_port(), lti.get_input_port())
        law = builder.AddNamedSystem("law", VelocityFreePoseTrackingLaw(mass, inertia, kp))
        builder.Connect(error.get_output_port(), law.GetInputPort("pose_error"))
        builder.Connect(lti.get_output_port(), law.GetInputPort("filter_output"))
        builder.ExportInput(error.GetInputPort("pose"), "pose")
        builder.ExportInput(error.GetInputPort("reference_pose"), "reference_pose")
        if filter_period is not None:
            builder.ExportInput(sampled_error.GetInputPort("pose"), "sampled_pose")
            builder.ConnectInput("reference_pose", sampled_error.GetInputPort("reference_pose"))
        builder.ExportInput(law.GetInputPort("reference_dual_velocity"), "reference_dual_velocity")
        builder.ExportInput(
            law.GetInputPort("reference_dual_acceleration"), "reference_dual_acceleration"
        )
        builder.ExportOutput(law.get_output_port(), "dual_force")
        builder.ExportOutput(lti.get_output_port(), "filter_output")
        builder.BuildInto(self)

    @classmethod
    def from_config(
        cls,
        config: VelocityFree,
        mass: float,
        inertia: np.ndarray,
        initial_pose_error: np.ndarray | None = None,
        filter_period: float | None = None,
    ) -> "VelocityFreePoseTracker":
        """The tracker of a :class:`VelocityFree` configuration for a body of this mass and
        inertia; ``filter_initial_state: pose_error`` needs q_BD(0), ``initial_pose_error``;
        ``filter: zoh`` needs the sample period of its pose, ``filter_period``. ``config``
        is checked (:meth:`VelocityFree.check`)."""
        x_p_0 = None
        if config.filter_initial_state == "pose_error":
            if initial_pose_error is None:
                raise ValueError("filter_initial_state pose_error needs the initial q_BD (8)")
            x_p_0 = initial_pose_error
        if config.filter == "zoh":
            if filter_period is None:
                raise ConfigError(
                    "controller.filter zoh samples the pose measurements: it needs their "
                    "period (a pose_sensor)"
                )
            positive(filter_period, "filter_period")
        else:
            filter_period = None
        return cls(mass, inertia, config.kp, config.kd, config.kf, x_p_0, filter_period)
