"""Pulse-width modulation of the thrusters with a Schmitt trigger (seed §6.5).

Every carrier period (10 Hz) each thruster's commanded thrust T_i sets a duty cycle
T_i / T_i,max clipped to [0, 1] (100% for T_i,max <= T_i <= T_i,max,LP, Figure 50); a Schmitt
trigger (dead zone with hysteresis) gates it: the thruster turns on when T_i > T_on and off when
T_i < T_off, and between the two keeps its previous state. The valve opens at the start of the
period and closes after duty x period.

The edges happen at their exact times, in one of two forms:

- for a continuous consumer (``step`` None), the command is 1 or 0: the valve opens at the
  periodic event and closes where a witness function (the time to that valve's close) crosses
  zero, which the simulator isolates;
- for a consumer sampled every ``step`` seconds (the discrete platform's valves), the command
  is the fraction of [t, t + step) during which the valve is open, opening at t: a period
  starts on a step boundary, so the closing edge inside a step is carried exactly by the
  fraction, and no witness or step refinement is needed.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import (
    BasicVector,
    Context,
    UnrestrictedUpdateEvent,
    WitnessFunctionDirection,
)

import dqdrake.compiled as compiled
from dqdrake.compiled import kernel
from dqdrake.systems.lean_leaf_system import LeanLeafSystem

N_THRUSTERS = 12


def schmitt(on: np.ndarray, T: np.ndarray, T_on: float, T_off: float) -> np.ndarray:
    """The trigger's new state: on above T_on, off below T_off, unchanged between."""
    return np.where(T > T_on, True, np.where(T < T_off, False, on))


def duty_cycle(T: np.ndarray, T_max: np.ndarray, on: np.ndarray) -> np.ndarray:
    """T / T_max clipped to [0, 1], zero where the trigger is off (Figure 50)."""
    return np.where(on, np.clip(T / T_max, 0.0, 1.0), 0.0)


class PwmSchmitt(LeanLeafSystem):
    """Thrust commands to valve open/closed commands.

    .. pydrake_system::

        name: PwmSchmitt
        input_ports:
        - thrust_command
        output_ports:
        - valve_command
        - duty_cycle

    With ``step``, no witness functions (the simulator does not ask this system for any);
    without, an instance of the witness-declaring subclass.

    ``thrust_command``: T_i [N] (12), read at the start of each carrier period;
    ``valve_command``: 1 (open) or 0 (closed) per thruster, or with ``step`` the open fraction
    of the coming step (compiled: evaluated at every plant step); ``duty_cycle``: this
    period's duty. Without ``step`` the simulator must have an accuracy set
    (``context.SetAccuracy``) to isolate the edges.
    """

    def __new__(cls, *args, **kwargs):
        step = kwargs.get("step", args[4] if len(args) > 4 else None)
        return super().__new__(_PwmSchmittClosingWitnesses if step is None else cls)

    def __init__(
        self,
        T_max: np.ndarray,
        T_on: float = 0.1,
        T_off: float = 0.075,
        carrier_hz: float = 10.0,
        step: float | None = None,
    ) -> None:
        super().__init__()
        self._T_max = np.asarray(T_max, float)
        if self._T_max.shape != (N_THRUSTERS,) or np.any(self._T_max <= 0.0):
            raise ValueError(f"T_max must be {N_THRUSTERS} positive thrusts")
        if not 0.0 <= T_off <= T_on:
            raise ValueError(f"need 0 <= T_off <= T_on, got T_off={T_off}, T_on={T_on}")
        if not carrier_hz > 0.0:
            raise ValueError(f"carrier_hz must be positive, got {carrier_hz}")
        self._T_on, self._T_off, self._P = float(T_on), float(T_off), 1.0 / carrier_hz
        self._step = None if step is None else float(step)
        if self._step is not None:
            ratio = self._P / self._step
            if not (self._step > 0.0 and abs(ratio - round(ratio)) < 1e-9 and ratio >= 1):
                raise ValueError(f"step must divide the carrier period {self._P} s, got {step}")
        self._T = self.DeclareVectorInputPort("thrust_command", N_THRUSTERS)
        # [trigger on (12), duty (12), closed this period (12), period start]
        x0 = np.zeros(3 * N_THRUSTERS + 1)
        x0[-1] = -self._P  # no period has started yet
        index = self.DeclareDiscreteState(BasicVector(x0))
        # The group as an int: pydrake's int overloads of the state accessors are the fast ones.
        self._x, state = int(index), {self.discrete_state_ticket(index)}
        self.DeclarePeriodicUnrestrictedUpdateEvent(self._P, 0.0, self._start_period)
        self.DeclareForcedUnrestrictedUpdateEvent(self._start_period)  # a test steps it alone
        # One witness per valve: the time left to its closing (the simulator isolates the zero).
        self._witnesses = [
            self.MakeWitnessFunction(
                f"valve {i + 1} closing",
                WitnessFunctionDirection.kPositiveThenNonPositive,
                lambda context, i=i: (
                    self._close_times(self._state(context))[i] - context.get_time()
                ),
                UnrestrictedUpdateEvent(
                    lambda context, event, state, i=i: self._close(context, state, i)
                ),
            )
            for i in range(N_THRUSTERS)
        ]
        if self._step is None:
            self.DeclareVectorOutputPort(
                "valve_command",
                N_THRUSTERS,
                self._calc_valves,
                prerequisites_of_calc=state | {self.time_ticket()},
            )
        else:
            # At a period's first instant the fraction comes from the new duty (feedthrough of
            # the thrust command), so a consumer sampling then sees this period, not the last.
            self.DeclareVectorOutputPort(
                "valve_command",
                N_THRUSTERS,
                self._calc_fractions,
                prerequisites_of_calc=state | {self.time_ticket(), self._T.ticket()},
            )
        self.DeclareVectorOutputPort(
            "duty_cycle",
            N_THRUSTERS,
            lambda context, out: out.SetFromVector(
                self._state(context)[N_THRUSTERS : 2 * N_THRUSTERS]
            ),
            prerequisites_of_calc=state,
        )

    def _state(self, context: Context) -> np.ndarray:
        return context.get_discrete_state(self._x).get_value()

    def _close_times(self, x: np.ndarray) -> np.ndarray:
        return x[-1] + x[N_THRUSTERS : 2 * N_THRUSTERS] * self._P

    def _close(self, context: Context, state, i: int) -> None:
        """The isolated crossing may lie an ulp before the close time: mark the valve closed
        so that the next step sees it closed from its start."""
        x = self._state(context).copy()
        x[2 * N_THRUSTERS + i] = 1.0
        state.get_mutable_discrete_state().get_mutable_vector(0).SetFromVector(x)

    def _new_period(self, context: Context) -> np.ndarray:
        """The state for a period starting now: the trigger and duty from the thrust command."""
        x = self._state(context).copy()
        T = self._T.Eval(context)
        on = schmitt(x[:N_THRUSTERS] > 0.5, T, self._T_on, self._T_off)
        x[:N_THRUSTERS] = on
        x[N_THRUSTERS : 2 * N_THRUSTERS] = duty_cycle(T, self._T_max, on)
        x[2 * N_THRUSTERS : 3 * N_THRUSTERS] = 0.0
        x[-1] = context.get_time()
        return x

    def _start_period(self, context: Context, state) -> None:
        state.get_mutable_discrete_state().get_mutable_vector(0).SetFromVector(
            self._new_period(context)
        )

    def _calc_fractions(self, context: Context, output: BasicVector) -> None:
        x, t = self._state(context), context.get_time()
        if compiled.ENABLED:
            out = output.get_mutable_value()
            if not _step_fractions(x, t, self._P, self._step, out):
                _step_fractions(self._new_period(context), t, self._P, self._step, out)
            return
        periods = t / self._P
        if abs(periods - round(periods)) < 1e-9 * max(1.0, periods) and t > x[-1]:
            x = self._new_period(context)
        duty = x[N_THRUSTERS : 2 * N_THRUSTERS]
        left = duty * self._P - (t - x[-1])
        output.SetFromVector(np.where(duty >= 1.0, 1.0, np.clip(left / self._step, 0.0, 1.0)))

    def _calc_valves(self, context: Context, output: BasicVector) -> None:
        x = self._state(context)
        elapsed = context.get_time() - x[-1]
        duty, closed = x[N_THRUSTERS : 2 * N_THRUSTERS], x[2 * N_THRUSTERS : 3 * N_THRUSTERS]
        # A full duty keeps the valve open up to and including the next period's start.
        open_ = ((elapsed < duty * self._P) | (duty >= 1.0)) & (closed < 0.5)
        output.SetFromVector(open_.astype(float))


@kernel
def _step_fractions(x, t, P, step, out):
    """PwmSchmitt's open fractions of the step [t, t + step) from its state x, compiled: False
    (out untouched) when a period starts at t and x is still the last one's."""
    periods = t / P
    if abs(periods - round(periods)) < 1e-9 * max(1.0, periods) and t > x[-1]:
        return False
    for i in range(N_THRUSTERS):
        duty = x[N_THRUSTERS + i]
        out[i] = 1.0 if duty >= 1.0 else min(max((duty * P - (t - x[-1])) / step, 0.0), 1.0)
    return True


class _PwmSchmittClosingWitnesses(PwmSchmitt):
    """PwmSchmitt without ``step``: the valves close at witness functions."""

    def DoGetWitnessFunctions(self, context: Context):
        """The valves that close inside this period (0 < duty < 1). The set must not depend on
        the time within the period: a step's start and end must see the same witnesses."""
        duty = self._state(context)[N_THRUSTERS : 2 * N_THRUSTERS]
        return [self._witnesses[i] for i in np.flatnonzero((duty > 0.0) & (duty < 1.0))]
