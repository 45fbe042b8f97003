"""The base of every sampled sensor: ``[k, z]`` measurements with dropouts and latency.

Timing (docs, guide: "Measurement ports"): sample k is taken at t_k = (k - 1) / rate. At a sample
instant the output is the new sample, formed from the input at that instant (no lag for a
consumer stepping at the same instant); between instants it holds the last sample. A dropped
sample (a dropout window, or at random with a given probability) is not produced: the output
keeps the last valid [k, z], so the consumer sees no new k. With a latency the sample taken at
t_k is delivered at t_k + latency (latency < 1 / rate).

Noise: sample k's noise eta_k comes from a generator seeded by (seed, stream, k); streams keep
the sensors of one scenario independent. The same seed gives bit-identical streams. The draws
of 128 consecutive samples are made together, once per process (:mod:`dqdrake.sensors.sampling`
keeps them, a cache of a pure function), so a sample's noise and its random dropout cost a
lookup wherever they are needed: the output at the instant, the instant's event, a test.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import BasicVector, Context, ValueProducer

from dqdrake.sensors.sampling import check_rate, sample_count, sample_noise, sample_uniform
from dqdrake.systems.lean_leaf_system import LeanLeafSystem

_INSTANT = 1e-9  # |t rate - round(t rate)| below this: t is a sample instant
_DROPOUT_STREAM = 7919  # offset of the stream deciding random dropouts


class SampledSensor(LeanLeafSystem):
    """Subclasses declare their input ports, then call :meth:`declare_measurement` with the
    noise standard deviations (one per measurement entry), and implement
    ``measure_with(context, k, eta) -> z``: sample k from the inputs with the noise eta."""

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

    @property
    def latency(self) -> float:
        """From a sample's instant to its delivery [s] (0: delivered at once)."""
        return self._latency

    def declare_measurement(self, sigma: np.ndarray, z_0: np.ndarray | None = None) -> None:
        """The discrete state, the last delivered [k, z] (with latency, also the pending
        [k, z]), and the sampling events; ``sigma``: the noise standard deviation of each entry
        of z; ``z_0``: what the output holds before the first sample. The current [k, z] is
        evaluated once per time, input and state, shared by the outputs and the instant's event
        (see :meth:`declare_output`)."""
        self._sigma = np.asarray(sigma, dtype=float)
        self._n = n = len(self._sigma)
        z_0 = np.zeros(n) if z_0 is None else np.asarray(z_0, float)
        held = np.concatenate(([0.0], z_0))
        # The groups as ints: pydrake's int overloads of the state accessors are the fast ones.
        self._x = int(self.DeclareDiscreteState(BasicVector(held)))
        period = 1.0 / self._rate
        if self._latency > 0.0:
            self._pending = int(self.DeclareDiscreteState(BasicVector(held)))
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._store_pending)
            self.DeclarePeriodicDiscreteUpdateEvent(period, self._latency, self._deliver)
            self.DeclareForcedDiscreteUpdateEvent(self._store_and_deliver)  # a test steps it alone
        else:
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._store)
            self.DeclareForcedDiscreteUpdateEvent(self._store)  # a test steps it alone
        self._held = held
        self._current = None  # the current [k, z]: an output port or a cache entry
        self._entry = None

    def measure_with(self, context: Context, k: int, eta: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def measure(self, context: Context, k: int) -> np.ndarray:
        """Sample k from the inputs in ``context``, with its own noise eta_k."""
        return self.measure_with(context, k, self.noise(k))

    def noise(self, k: int) -> np.ndarray:
        """eta_k: N(0, sigma^2) per entry, from the generator of (seed, stream, k)."""
        return sample_noise(self._seed, self._stream, k, self._sigma)

    def sample_time(self, k: int) -> float:
        return (k - 1) / self._rate

    def valid(self, k: int) -> bool:
        """False when sample k is dropped."""
        if self._windows:
            t = self.sample_time(k)
            if any(start <= t < end for start, end in self._windows):
                return False
        if self._p_drop > 0.0:
            return sample_uniform(self._seed, self._stream + _DROPOUT_STREAM, k) >= self._p_drop
        return True

    def _sample_here(self, context: Context) -> int | None:
        """k if the context's time is a sample instant, else None."""
        t = context.get_time()
        x = t * self._rate
        return sample_count(t, self._rate) if abs(x - round(x)) < _INSTANT else None

    def _sample(self, context: Context, k: int) -> np.ndarray:
        """[k, z] of sample k from the inputs in ``context``."""
        return np.concatenate(([float(k)], self.measure_with(context, k, self.noise(k))))

    def current(self, context: Context) -> np.ndarray:
        """[k, z] as the output delivers it now."""
        if self._latency == 0.0:
            k = self._sample_here(context)
            if k is not None and self.valid(k):
                return self._sample(context, k)
        return context.get_discrete_state(self._x).get_value().copy()

    def _store(self, context: Context, state) -> None:
        """Sample k (unless dropped: the last [k, z] stays) into [k, z]; at its instant, the
        current one, which a consumer may already have evaluated."""
        k = sample_count(context.get_time(), self._rate)
        if not self.valid(k):
            return
        if self._sample_here(context) == k:
            s = self.current(context) if self._current is None else self._current.Eval(context)
        else:
            s = self._sample(context, k)
        state.get_mutable_vector(self._x).SetFromVector(s)

    def _store_pending(self, context: Context, state) -> None:
        """Sample k (unless dropped) into the pending [k, z]."""
        k = sample_count(context.get_time(), self._rate)
        if self.valid(k):
            state.get_mutable_vector(self._pending).SetFromVector(self._sample(context, k))

    def _deliver(self, context: Context, state) -> None:
        self._deliver_from(context.get_discrete_state(self._pending).get_value(), state)

    def _deliver_from(self, pending: np.ndarray, state) -> None:
        """The pending [k, z] as the delivered one."""
        state.get_mutable_vector(self._x).SetFromVector(pending)

    def _store_and_deliver(self, context: Context, state) -> None:
        """The two periodic events of a sample, a latency apart, in one step (the forced
        update): sample k into the pending [k, z], then deliver it."""
        self._store_pending(context, state)
        self._deliver_from(state.get_vector(self._pending).get_value(), state)

    def declare_output(self, name: str, size: int, transform=None) -> None:
        """An output [k, transform(z)] (size 1 + ``size``) of the current measurement. The first
        output without a transform is the current [k, z] itself (Drake caches it; the instant's
        event reads it); any other reads a cache entry of it."""
        depends = {self.time_ticket(), self.all_input_ports_ticket(), self.xd_ticket()}
        if transform is None and self._current is None:
            self._current = self.DeclareVectorOutputPort(
                name,
                1 + size,
                lambda context, out: out.SetFromVector(self.current(context)),
                depends,
            )
            return
        if self._entry is None:
            self._entry = self.DeclareCacheEntry(
                "current [k, z]",
                ValueProducer(
                    allocate=lambda: Value[object](self._held),
                    calc=lambda context, value: value.set_value(self.current(context)),
                ),
                depends,
            )
            if self._current is None:
                self._current = self._entry
        entry = self._entry

        def calc(context: Context, out: BasicVector) -> None:
            s = entry.Eval(context)
            out.SetFromVector(s if transform is None else np.concatenate((s[:1], transform(s[1:]))))

        self.DeclareVectorOutputPort(name, 1 + size, calc, {entry.ticket()})
