"""The inertia-free pose tracker of Theorem 3 (Eq. 158) and its nonadaptive form (Eq. 166).

:class:`InertiaFree` is its configuration for a chaser in orbit (``controller: !InertiaFree``);
this module is loaded by ``yaml_load_typed``, so its annotations are real types.
"""

import dataclasses as dc

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, Context, LeafSystem_, ValueProducer

import dqdrake.compiled as compiled
from dqdrake.algebra import dual_inertia_matrix, vectorize_dual_inertia
from dqdrake.config import ConfigError, positive, vector
from dqdrake.control.inertia_free import (
    EnvironmentModel,
    InertiaFreeGains,
    TrackingFloats,
    disturbance_rate_from_floats,
    dual_force_from_floats,
    gravity_free_dual_force,
    gravity_free_rates,
    gravity_free_terms,
    mass_inertia_rate_from_floats,
    tracking_floats,
)
from dqdrake.systems.lean_leaf_system import LeanLeafSystem


@dc.dataclass
class InertiaFree:
    """Theorem 3, Eq. (158) (``adaptive: true``) or Eq. (166) with the true M and f_d.

    Gains are 3x3 matrices, their diagonals or one number times the identity (K_i: 7x7, 7
    entries or a number); v_M_0 = initial
    [I11, I12, I13, I22, I23, I33, m] estimate, f_d_0 = initial [f_d, tau_d] estimate.
    ``adapt_disturbance: false`` holds f_d_hat at f_d_0 (Proposition 4: f_d known).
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
    adapt_disturbance: bool = True
    model_gravity: bool = True
    model_j2: bool = True
    model_gravity_gradient: bool = True

    def gains(self) -> InertiaFreeGains:
        """The gains as matrices (a number is that number times the identity, a diagonal its
        diagonal matrix)."""
        return InertiaFreeGains(
            *(_gain_matrix(getattr(self, name), size, name) for name, size in INERTIA_FREE_GAINS)
        )

    def model(self) -> EnvironmentModel:
        return EnvironmentModel(self.model_gravity, self.model_j2, self.model_gravity_gradient)

    def check(self, path: str = "controller") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid; the gains
        and the initial estimates become numpy arrays, each gain in the form it was given (a
        number, a diagonal or a matrix: a Monte Carlo dispersion of a gain draws that form)."""
        for name, size in INERTIA_FREE_GAINS:
            _gain_matrix(getattr(self, name), size, f"{path}.{name}")
            setattr(self, name, np.asarray(getattr(self, name), dtype=float))
        self.v_M_0 = vector(self.v_M_0, 7, f"{path}.v_M_0")
        self.f_d_0 = vector(self.f_d_0, 6, f"{path}.f_d_0")
        positive(self.freeze_adaptation_until, f"{path}.freeze_adaptation_until", allow_zero=True)


INERTIA_FREE_GAINS = (
    ("K_r", 3),
    ("K_q", 3),
    ("K_v", 3),
    ("K_omega", 3),
    ("K_i", 7),
    ("K_f", 3),
    ("K_tau", 3),
)


def _gain_matrix(value, size: int, field: str) -> np.ndarray:
    K = np.asarray(value, dtype=float)
    if K.shape == ():
        return positive(float(K), field) * np.eye(size)
    if K.shape == (size,):
        K = np.diag(K)
    if K.shape != (size, size):
        raise ConfigError(
            f"{field} must be a number times the identity, {size} diagonal entries or a "
            f"{size}x{size} matrix, got shape {K.shape}"
        )
    if not np.allclose(K, K.T) or np.linalg.eigvalsh(K)[0] <= 0.0:
        raise ConfigError(f"{field} must be symmetric positive definite")
    return K


class InertiaFreePoseTracker(LeanLeafSystem):
    """The control dual force f^B_c of Eq. (158), adapting v(M_hat) and f_d_hat (Eqs. 160-161).

    .. pydrake_system::

        name: InertiaFreePoseTracker
        input_ports:
        - pose
        - dual_velocity
        - reference_pose
        - reference_dual_velocity
        - reference_dual_acceleration
        output_ports:
        - dual_force
        - mass_inertia_estimate
        - disturbance_estimate

    ``pose`` q_BI (8, I = ECI), ``dual_velocity`` w^B_B/I (6), reference as for the Chapter 3
    trackers. ``dual_force`` is the control f^B_c = [f, tau] (6), not the total force: the
    modelled gravity, J2 and gravity gradient (``model``) are compensated with M_hat inside.
    ``mass_inertia_estimate`` is v(M_hat) = [I11, I12, I13, I22, I23, I33, m] and
    ``disturbance_estimate`` f_d_hat (continuous state; constant when not adaptive).

    Nonadaptive (Eq. 166): ``adaptive=False`` and the estimates are held at ``v_M_0`` and
    ``f_d_0`` (pass the true values). Adaptation is frozen before ``freeze_until`` seconds;
    ``adapt_disturbance=False`` holds f_d_hat at ``f_d_0`` (a known disturbance, Proposition 4).

    ``period`` > 0 (an on-board computer's cycle, with every input held over it by a
    ZeroOrderHold of the same period): the estimates are discrete state, advanced at each tick
    by ``period`` times the rates of Eqs. (160)-(161). The rates depend on the held inputs only,
    not on the estimates, so this is the exact integral over the cycle, with no continuous
    state for the simulator to integrate. The tracker is then a
    :class:`SampledInertiaFreePoseTracker`.
    """

    def __new__(cls, *args, **kwargs):
        period = kwargs.get("period", args[7] if len(args) > 7 else 0.0)
        sampled = cls is InertiaFreePoseTracker and float(period) > 0.0
        return super().__new__(SampledInertiaFreePoseTracker if sampled else cls)

    def __init__(
        self,
        gains: InertiaFreeGains,
        model: EnvironmentModel,
        v_M_0: np.ndarray,
        f_d_0: np.ndarray,
        adaptive: bool = True,
        freeze_until: float = 0.0,
        adapt_disturbance: bool = True,
        period: float = 0.0,
    ) -> None:
        super().__init__()
        self._period = float(period)
        self._adapt_disturbance = adapt_disturbance
        self._gains, self._model = gains, model
        # Without gravitational terms and with a diagonal K_i, the cycle has compiled kernels.
        self._gravity_free = not (model.gravity or model.j2 or model.gravity_gradient) and (
            gains._K_i is not None
        )
        self._adaptive, self._freeze_until = adaptive, float(freeze_until)
        self._pose = self.DeclareVectorInputPort("pose", 8)
        self._w = self.DeclareVectorInputPort("dual_velocity", 6)
        self._q_DI = self.DeclareVectorInputPort("reference_pose", 8)
        self._w_DI = self.DeclareVectorInputPort("reference_dual_velocity", 6)
        self._wdot_DI = self.DeclareVectorInputPort("reference_dual_acceleration", 6)
        x0 = BasicVector(np.concatenate((v_M_0, f_d_0)))
        if self._period > 0.0:
            self.DeclareDiscreteState(x0)
            self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._tick)
            self.DeclareForcedDiscreteUpdateEvent(self._tick)  # a test steps it alone
            estimates = self.xd_ticket()
        else:
            self.DeclareContinuousState(x0)
            estimates = self.xc_ticket()
        # The output and the adaptation share the tracking terms: computed once per context.
        self._terms = self.DeclareCacheEntry(
            "tracking_terms",
            ValueProducer(
                allocate=lambda: AbstractValue.Make(None),
                calc=lambda context, value: value.set_value(self._calc_terms(context)),
            ),
            prerequisites_of_calc={self.all_input_ports_ticket()},
        )
        self.DeclareVectorOutputPort(
            "dual_force",
            6,
            self._calc_force,
            prerequisites_of_calc={estimates, self._terms.ticket()},
        )
        self.DeclareVectorOutputPort(
            "mass_inertia_estimate",
            7,
            lambda context, out: out.SetFromVector(self._estimates(context)[0]),
            prerequisites_of_calc={estimates},
        )
        self.DeclareVectorOutputPort(
            "disturbance_estimate",
            6,
            lambda context, out: out.SetFromVector(self._estimates(context)[1]),
            prerequisites_of_calc={estimates},
        )

    @classmethod
    def from_config(
        cls,
        config: InertiaFree,
        mass: float,
        inertia: np.ndarray,
        f_d: np.ndarray | None = None,
    ) -> "InertiaFreePoseTracker":
        """The tracker of an :class:`InertiaFree` configuration. Adaptive, it starts from
        v_M_0 and f_d_0; nonadaptive (Eq. 166), it is handed the body's true v(M) and the
        true disturbance ``f_d`` (zero if None). ``config`` is checked
        (:meth:`InertiaFree.check`)."""
        if config.adaptive:
            v_M_0, f_d_0 = config.v_M_0, config.f_d_0
        else:
            v_M_0 = vectorize_dual_inertia(dual_inertia_matrix(mass, inertia))
            f_d_0 = f_d if f_d is not None else np.zeros(6)
        return cls(
            config.gains(),
            config.model(),
            v_M_0,
            f_d_0,
            config.adaptive,
            config.freeze_adaptation_until,
            adapt_disturbance=config.adapt_disturbance,
        )

    def _estimates(self, context: Context) -> tuple[np.ndarray, np.ndarray]:
        if self._period > 0.0:
            x = context.get_discrete_state_vector().get_value()
        else:
            x = context.get_continuous_state_vector().CopyToVector()
        return x[:7], x[7:]

    def _calc_terms(self, context: Context) -> TrackingFloats | np.ndarray:
        """The tracking terms: TrackingFloats, or on the compiled path the terms vector of
        :func:`~dqdrake.control.inertia_free.gravity_free_terms`."""
        if self._gravity_free and compiled.ENABLED:
            g = self._gains
            return gravity_free_terms(self._pose.Eval(context), self._q_DI.Eval(context),
                                      self._w.Eval(context), self._w_DI.Eval(context),
                                      self._wdot_DI.Eval(context), g._K_q, g._K_r)  # fmt: skip
        return tracking_floats(
            self._gains,
            self._model,
            self._pose.Eval(context),
            self._q_DI.Eval(context),
            self._w.Eval(context),
            self._w_DI.Eval(context),
            self._wdot_DI.Eval(context),
        )

    def _calc_force(self, context: Context, output: BasicVector) -> None:
        v_M, f_d = self._estimates(context)
        terms, g = self._terms.Eval(context), self._gains
        if isinstance(terms, np.ndarray):
            output.SetFromVector(gravity_free_dual_force(terms, v_M, f_d, g._K_v, g._K_omega))
            return
        output.SetFromVector(dual_force_from_floats(v_M, f_d, g, self._model, terms))

    def _rates(self, context: Context) -> tuple[np.ndarray, np.ndarray | None] | None:
        """(d v(M_hat)/dt, d f_d_hat/dt or None when f_d_hat is held), or None when nothing
        adapts; they depend on the tracking terms only, not on the estimates being integrated."""
        if not self._adaptive or context.get_time() < self._freeze_until:
            return None
        terms = self._terms.Eval(context)
        if isinstance(terms, np.ndarray):
            g = self._gains
            dv, df = gravity_free_rates(terms, g._K_i, g._K_f, g._K_tau)
            return dv, df if self._adapt_disturbance else None
        dv = mass_inertia_rate_from_floats(self._gains, self._model, terms)
        if not self._adapt_disturbance:
            return dv, None
        return dv, disturbance_rate_from_floats(self._gains, terms)

    def DoCalcTimeDerivatives(self, context: Context, derivatives) -> None:
        x_dot = np.zeros(13)
        rates = self._rates(context)
        if rates is not None:
            x_dot[:7] = rates[0]
            if rates[1] is not None:
                x_dot[7:] = rates[1]
        derivatives.get_mutable_vector().SetFromVector(x_dot)

    def _tick(self, context: Context, state) -> None:
        rates = self._rates(context)
        if rates is None:
            return
        # Drake starts ``state`` from the estimates before the tick.
        x = state.get_mutable_vector().get_mutable_value()
        x[:7] += self._period * rates[0]
        if rates[1] is not None:
            x[7:] += self._period * rates[1]


class SampledInertiaFreePoseTracker(InertiaFreePoseTracker):
    """What ``InertiaFreePoseTracker(..., period=P)`` with P > 0 makes: discrete estimates, no
    time derivatives (the same ports, state and events).
    Drake asks every system of a diagram with continuous state (a continuous plant) for its
    derivatives; pydrake's own C++ method under the name tells pybind11 that this class does
    not override it (as :class:`~dqdrake.systems.LeanLeafSystem` does for the witness query),
    so those evaluations do not call into Python."""

    DoCalcTimeDerivatives = LeafSystem_[float].DoCalcTimeDerivatives
