"""PlatformReference: its three ports are reference_signals of the profile at the context's
time, from one evaluation of the profile per time (ReferenceSignals, split by a
Demultiplexer)."""

import numpy as np

from dqdrake.platform.reference import (
    SIGNALS,
    FivePhasePoseReference,
    PlatformReference,
    reference_signals,
)


def test_the_ports_are_the_profiles_signals_at_the_contexts_time():
    profile = FivePhasePoseReference()
    reference = PlatformReference(profile)
    context = reference.CreateDefaultContext()
    for t in (0.0, 3.7, 41.25, 123.0):
        context.SetTime(t)
        expected = reference_signals(profile, t)
        for name, value in zip(SIGNALS, expected, strict=True):
            np.testing.assert_array_equal(reference.GetOutputPort(name).Eval(context), value)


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
