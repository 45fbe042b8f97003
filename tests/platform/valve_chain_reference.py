"""The platform's valve chain as it was before it became Drake library systems (dqdrake
0.x): stuck-valve faults and the exact per-step valve lag as Python LeafSystems, kept
verbatim as the reference the library systems are checked against."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, Context, LeafSystem, ValueProducer


class ValveFaults(LeafSystem):
    def __init__(self, faults) -> None:
        super().__init__()
        self._faults = list(faults)
        self._u = self.DeclareVectorInputPort("valve_command", 12)
        self.DeclareVectorOutputPort("valve_command_applied", 12, self._calc)

    def _calc(self, context: Context, output: BasicVector) -> None:
        u = self._u.Eval(context).copy() if self._u.HasValue(context) else np.zeros(12)
        t = context.get_time()
        for f in self._faults:
            if f.start <= t < f.end:
                u[f.thruster - 1] = 1.0 if f.stuck == "open" else 0.0
        output.SetFromVector(u)


def valve_step(x0, fraction, tau, h):
    d_open = np.clip(fraction, 0.0, 1.0) * h
    d_closed = h - d_open
    e_open, e_closed = np.exp(-d_open / tau), np.exp(-d_closed / tau)
    x_mid = 1.0 + (x0 - 1.0) * e_open
    area = d_open + (x0 - 1.0) * tau * (1.0 - e_open) + x_mid * tau * (1.0 - e_closed)
    return x_mid * e_closed, area / h


class ValveLag(LeafSystem):
    def __init__(self, tau: np.ndarray, h: float) -> None:
        super().__init__()
        self._tau, self._h = np.array(tau, float), float(h)
        self._u = self.DeclareVectorInputPort("valve_command", 12)
        self._x = self.DeclareDiscreteState(12)
        self.DeclarePeriodicDiscreteUpdateEvent(self._h, 0.0, self._update)
        self._step = self.DeclareCacheEntry(
            "step",
            ValueProducer(
                allocate=lambda: AbstractValue.Make(None),
                calc=lambda context, value: value.set_value(
                    valve_step(
                        context.get_discrete_state(self._x).get_value(),
                        self._u.Eval(context),
                        self._tau,
                        self._h,
                    )
                ),
            ),
            prerequisites_of_calc={self.xd_ticket(), self._u.ticket()},
        )
        self.DeclareVectorOutputPort(
            "opening",
            12,
            lambda context, out: out.SetFromVector(self._step.Eval(context)[1]),
            prerequisites_of_calc={self._step.ticket()},
        )

    def _update(self, context: Context, state) -> None:
        state.get_mutable_vector(self._x).SetFromVector(self._step.Eval(context)[0])
