"""The base of every sampled sensor: ``[k, z]`` measurements with dropouts and latency.

Timing (README, "Measurement ports"): sample k is taken at t_k = (k - 1) / rate. At a sample
instant the output is the new sample, formed from the input at that instant (no lag for a
consumer stepping at the same instant); between instants it holds the last sample. A dropped
sample (a dropout window, or at random with a given probability) is not produced: the output
keeps the last valid [k, z], so the consumer sees no new k. With a latency the sample taken at
t_k is delivered at t_k + latency (latency < 1 / rate).

Noise: sample k's noise comes from a generator seeded by (seed, stream, k); streams keep the
sensors of one scenario independent. The same seed gives bit-identical streams.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from dqdrake.sensors.sampling import check_rate, sample_count

_INSTANT = 1e-9  # |t rate - round(t rate)| below this: t is a sample instant
_DROPOUT_STREAM = 7919  # offset of the stream deciding random dropouts


class SampledSensor(LeafSystem):
    """Subclasses declare their input ports, then call :meth:`declare_measurement` with the
    measurement size, and implement ``measure(context, k) -> z``."""

    def __init__(
        self,
        rate_hz: float,
        seed: int,
        stream: int,
        dropout_windows=(),
        dropout_probability: float = 0.0,
        latency: float = 0.0,
    ) -> None:
        super().__init__()
        self._rate = check_rate(rate_hz)
        self._seed, self._stream = int(seed), int(stream)
        self._windows = [tuple(map(float, w)) for w in dropout_windows]
        for start, end in self._windows:
            if not end > start:
                raise ValueError(f"a dropout window must end after it starts, got {(start, end)}")
        if not 0.0 <= dropout_probability < 1.0:
            raise ValueError(f"dropout_probability must be in [0, 1), got {dropout_probability}")
        self._p_drop = float(dropout_probability)
        if not 0.0 <= latency < 1.0 / self._rate:
            raise ValueError(
                f"latency must be in [0, 1/rate) = [0, {1 / self._rate}), got {latency}"
            )
        self._latency = float(latency)

    def declare_measurement(self, size: int, z_0: np.ndarray | None = None) -> None:
        """The discrete state [k, z] delivered (and, with latency, [k, z] pending) and the
        sampling events; ``z_0`` is what the output holds before the first sample."""
        self._n = size
        z_0 = np.zeros(size) if z_0 is None else np.asarray(z_0, float)
        held = np.concatenate(([0.0], z_0))
        self._held = self.DeclareDiscreteState(BasicVector(held))
        period = 1.0 / self._rate
        if self._latency > 0.0:
            self._pending = self.DeclareDiscreteState(BasicVector(held))
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._store_pending)
            self.DeclarePeriodicDiscreteUpdateEvent(period, self._latency, self._deliver)
        else:
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._store)

    def measure(self, context: Context, k: int) -> np.ndarray:
        raise NotImplementedError

    def sample_time(self, k: int) -> float:
        return (k - 1) / self._rate

    def valid(self, k: int) -> bool:
        """False when sample k is dropped."""
        t = self.sample_time(k)
        if any(start <= t < end for start, end in self._windows):
            return False
        if self._p_drop > 0.0:
            u = np.random.default_rng((self._seed, self._stream + _DROPOUT_STREAM, k)).random()
            return u >= self._p_drop
        return True

    def _sample_here(self, context: Context) -> int | None:
        """k if the context's time is a sample instant, else None."""
        x = context.get_time() * self._rate
        return (
            sample_count(context.get_time(), self._rate) if abs(x - round(x)) < _INSTANT else None
        )

    def current(self, context: Context) -> np.ndarray:
        """[k, z] as the output delivers it now."""
        if self._latency == 0.0:
            k = self._sample_here(context)
            if k is not None and self.valid(k):
                return np.concatenate(([float(k)], self.measure(context, k)))
        return context.get_discrete_state(self._held).get_value()

    def _new_sample(self, context: Context, previous: np.ndarray) -> np.ndarray:
        k = sample_count(context.get_time(), self._rate)
        if not self.valid(k):
            return previous
        return np.concatenate(([float(k)], self.measure(context, k)))

    def _store(self, context: Context, state) -> None:
        previous = context.get_discrete_state(self._held).get_value()
        state.get_mutable_vector(self._held).SetFromVector(self._new_sample(context, previous))

    def _store_pending(self, context: Context, state) -> None:
        previous = context.get_discrete_state(self._pending).get_value()
        state.get_mutable_vector(self._pending).SetFromVector(self._new_sample(context, previous))

    def _deliver(self, context: Context, state) -> None:
        pending = context.get_discrete_state(self._pending).get_value()
        state.get_mutable_vector(self._held).SetFromVector(pending)

    def declare_output(self, name: str, size: int, transform=None) -> None:
        """An output [k, transform(z)] (size 1 + ``size``) of the current measurement."""

        def calc(context: Context, out: BasicVector) -> None:
            s = self.current(context)
            out.SetFromVector(s if transform is None else np.concatenate((s[:1], transform(s[1:]))))

        self.DeclareVectorOutputPort(name, 1 + size, calc)
