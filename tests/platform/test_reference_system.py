"""PlatformReference: its three ports are reference_signals of the profile at the context's
time, from one evaluation of the profile per time (ReferenceSignals, split by a
Demultiplexer)."""

import numpy as np

from dqdrake.platform.reference import (
    SIGNALS,
    FivePhasePoseReference,
    PlatformReference,
    reference_signals,
    signal_vector,
)


def test_the_ports_are_the_profiles_signals_at_the_contexts_time():
    profile = FivePhasePoseReference()
    reference = PlatformReference(profile)
    context = reference.CreateDefaultContext()
    # Every phase; the port runs the compiled kernel, reference_signals the numpy path (the
    # same bits where numpy's sin, cos and OpenBLAS are the kernel's, as on the development
    # machine).
    for t in (0.0, 3.7, 41.25, 77.7, 123.0, 175.0, 230.0):
        context.SetTime(t)
        expected = reference_signals(profile, t)
        for name, value in zip(SIGNALS, expected, strict=True):
            np.testing.assert_allclose(
                reference.GetOutputPort(name).Eval(context), value, rtol=1e-15, atol=1e-15
            )


def test_the_profile_is_evaluated_once_per_time_for_all_three_ports():
    calls = []

    class Counting(FivePhasePoseReference):
        def __call__(self, t):
            calls.append(t)
            return super().__call__(t)

    reference = PlatformReference(Counting())
    context = reference.CreateDefaultContext()
    context.SetTime(12.5)
    for name in SIGNALS:
        reference.GetOutputPort(name).Eval(context)
    assert calls == [12.5]


def test_the_profile_is_copied():
    profile = FivePhasePoseReference()
    reference = PlatformReference(profile)
    context = reference.CreateDefaultContext()
    context.SetTime(30.0)
    before = reference.GetOutputPort("pose").Eval(context)
    profile.radius *= 2.0
    context.SetTime(30.0 + 1e-9)
    context.SetTime(30.0)
    np.testing.assert_array_equal(reference.GetOutputPort("pose").Eval(context), before)


def test_the_signal_kernel_follows_reference_signals_on_any_profile():
    # A profile of random angles, rates, accelerations and translation: every term of the
    # kernel non-zero.
    rng = np.random.default_rng(14)

    def profile(t):
        return tuple(rng.normal(size=3) for _ in range(6))

    for _ in range(500):
        state = rng.bit_generator.state
        expected = np.concatenate(reference_signals(profile, 0.0))
        rng.bit_generator.state = state
        np.testing.assert_allclose(signal_vector(profile, 0.0), expected, rtol=1e-14, atol=1e-14)
