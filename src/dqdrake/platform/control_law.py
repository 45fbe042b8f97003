"""The platform's control law (seed §6.6): the inertia-free law of Eq. (158) configured
for the floor (:class:`PlatformController`) and :class:`PlatformControlLaw`, the law with its
100 Hz reference holds and the allocation command it hands the actuation. (No
``from __future__ import annotations`` here: ``yaml_load_typed`` reads the real types.)"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import (
    Diagram,
    DiagramBuilder,
)
from pydrake.systems.primitives import ZeroOrderHold

from dqdrake.config import positive, vector
from dqdrake.control import EnvironmentModel, InertiaFreeGains, InertiaFreePoseTracker
from dqdrake.platform.on_board import CONTROL_PERIOD
from dqdrake.systems import hold_first_sample

REFERENCE_INPUTS = (("reference_pose", 8), ("reference_dual_velocity", 6),
                    ("reference_dual_acceleration", 6))  # fmt: skip


@dc.dataclass
class PlatformController:
    """The inertia-free pose tracker on the platform (Eq. 158 without gravity terms, §6.6):
    gains (scalars times identity), the initial v(M_hat) = [I11, I12, I13, I22, I23, I33, m],
    the time the controller is switched on [s] (zero commands and frozen adaptation before),
    an extra adaptation freeze [s], and whether it adapts. ``adapt_disturbance`` (beyond the
    seed's platform code, its §7.1 item 10.3): also adapt f_d_hat = [f_d, tau_d] in S by
    Eq. (161) with K_f, K_tau (scalars times identity) from ``f_d_0``, e.g. against the
    floor's slope; off, f_d_hat stays at ``f_d_0``."""

    K_r: float = 0.1
    K_q: float = 0.1
    K_v: float = 15.0
    K_omega: float = 15.0
    K_i: float = 1e4
    v_M_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(7))
    on_after: float = 0.0
    freeze_adaptation_until: float = 0.0
    adaptive: bool = True
    adapt_disturbance: bool = False
    K_f: float = 1.0
    K_tau: float = 1.0
    f_d_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(6))

    def check(self, path: str = "controller") -> None:
        """Raise ConfigError naming ``<path>.<field>``; arrays become numpy."""
        for name in ("K_r", "K_q", "K_v", "K_omega", "K_i", "K_f", "K_tau"):
            positive(getattr(self, name), f"{path}.{name}")
        self.v_M_0 = vector(self.v_M_0, 7, f"{path}.v_M_0")
        self.f_d_0 = vector(self.f_d_0, 6, f"{path}.f_d_0")
        positive(self.on_after, f"{path}.on_after", allow_zero=True)
        positive(self.freeze_adaptation_until, f"{path}.freeze_adaptation_until", allow_zero=True)


def make_inertia_free_tracker(c: PlatformController) -> InertiaFreePoseTracker:
    """Eq. (158) on the platform (§6.6): no gravity, J2 or gravity-gradient terms, the
    disturbance adapted only with ``adapt_disturbance``, the adaptation advanced once per
    100 Hz cycle."""
    gains = InertiaFreeGains(
        *(x * np.eye(3) for x in (c.K_r, c.K_q, c.K_v, c.K_omega)),
        c.K_i * np.eye(7),
        c.K_f * np.eye(3),
        c.K_tau * np.eye(3),
    )
    return InertiaFreePoseTracker(
        gains,
        EnvironmentModel(False, False, False),
        c.v_M_0,
        np.asarray(c.f_d_0, float),
        adaptive=c.adaptive,
        freeze_until=max(c.on_after, c.freeze_adaptation_until),
        adapt_disturbance=c.adapt_disturbance,
        period=CONTROL_PERIOD,
    )


class PlatformControlLaw(Diagram):
    """The inertia-free pose tracker (Eq. 158) on the on-board estimate, with the reference
    read once per 100 Hz cycle (with every input held, the law's once-per-cycle adaptation
    update is the exact integral over the cycle).

    .. pydrake_system::

        name: PlatformControlLaw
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

    ``pose``, ``dual_velocity``: :class:`PlatformNavigation`'s; the reference: a
    :class:`dqdrake.control.PlatformReference`'s ports. Outputs: the
    :class:`dqdrake.control.InertiaFreePoseTracker`'s.
    """

    def __init__(self, controller: PlatformController | None = None) -> None:
        super().__init__()
        builder = DiagramBuilder()
        tracker = builder.AddNamedSystem(
            "controller", make_inertia_free_tracker(controller or PlatformController())
        )
        for port in ("pose", "dual_velocity"):
            builder.ExportInput(tracker.GetInputPort(port), port)
        for port, size in REFERENCE_INPUTS:
            hold = builder.AddNamedSystem(
                f"{port}_hold", hold_first_sample(ZeroOrderHold(CONTROL_PERIOD, size))
            )
            builder.ExportInput(hold.get_input_port(), port)
            builder.Connect(hold.get_output_port(), tracker.GetInputPort(port))
        for port in ("dual_force", "mass_inertia_estimate", "disturbance_estimate"):
            builder.ExportOutput(tracker.GetOutputPort(port), port)
        builder.BuildInto(self)
