"""The platform's control law (seed §6.6): the inertia-free law of Eq. (158)
(:class:`~dqdrake.control.InertiaFree`, with the platform's defaults :func:`platform_law`)
and :class:`PlatformControlLaw`, the law with its 100 Hz reference holds."""

import numpy as np
from pydrake.systems.framework import (
    Diagram,
    DiagramBuilder,
)
from pydrake.systems.primitives import ZeroOrderHold

from dqdrake.control import EnvironmentModel, InertiaFree, InertiaFreePoseTracker
from dqdrake.platform.on_board import CONTROL_PERIOD
from dqdrake.systems import hold_first_sample

REFERENCE_INPUTS = (("reference_pose", 8), ("reference_dual_velocity", 6),
                    ("reference_dual_acceleration", 6))  # fmt: skip


def platform_law() -> InertiaFree:
    """The inertia-free law's configuration on the platform by default (seed §6.7.1): gains
    that are numbers times the identity, the seed's K_i = 1e4, no gravitational terms (there
    is no orbit on the floor) and f_d_hat held at ``f_d_0``. ``adapt_disturbance`` (beyond the
    seed's platform code, its §7.1 item 10.3) adapts f_d_hat = [f_d, tau_d] in S by Eq. (161)
    with K_f, K_tau, e.g. against the floor's slope. A nonadaptive law holds M_hat at
    ``v_M_0`` (the platform does not know its true inertia)."""
    return InertiaFree(
        K_r=np.array(0.1), K_q=np.array(0.1), K_v=np.array(15.0), K_omega=np.array(15.0),
        K_i=np.array(1e4), K_f=np.array(1.0), K_tau=np.array(1.0), adapt_disturbance=False,
        model_gravity=False, model_j2=False, model_gravity_gradient=False,
    )  # fmt: skip


def make_inertia_free_tracker(c: InertiaFree, on_after: float = 0.0) -> InertiaFreePoseTracker:
    """Eq. (158) on the platform (§6.6) from a checked configuration: no gravity, J2 or
    gravity-gradient terms, the disturbance adapted only with ``adapt_disturbance``, the
    adaptation frozen until the controller is switched on (``on_after`` [s]) and advanced once
    per 100 Hz cycle."""
    return InertiaFreePoseTracker(
        c.gains(),
        EnvironmentModel(False, False, False),
        c.v_M_0,
        np.asarray(c.f_d_0, float),
        adaptive=c.adaptive,
        freeze_until=max(on_after, c.freeze_adaptation_until),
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

    ``controller``: a checked :class:`~dqdrake.control.InertiaFree` (default
    :func:`platform_law`); ``on_after`` [s]: the controller's switch-on time (its adaptation
    frozen before). ``pose``, ``dual_velocity``: :class:`PlatformNavigation`'s; the reference: a
    :class:`dqdrake.platform.PlatformReference`'s ports. Outputs: the
    :class:`dqdrake.control.InertiaFreePoseTracker`'s.
    """

    def __init__(self, controller: InertiaFree | None = None, on_after: float = 0.0) -> None:
        super().__init__()
        if controller is None:
            controller = platform_law()
            controller.check()
        builder = DiagramBuilder()
        tracker = builder.AddNamedSystem(
            "controller", make_inertia_free_tracker(controller, on_after)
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
