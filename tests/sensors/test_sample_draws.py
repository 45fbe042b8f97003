"""Each sample's generator is made once per process, with those of its block of 128 samples, and
the outputs are those of commit 5ddfc47 (which drew each sample again at each evaluation), to
the last bits in which numpy releases differ: the bench of tests/sensors/sensor_bench.py, run
with the code of 5ddfc47, recorded its outputs in tests/sensors/data/."""

from collections import Counter
from pathlib import Path

import numpy as np
import pytest
import sensor_bench
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, ZeroOrderHold

from dqdrake.algebra import dq_from_pose
from dqdrake.estimation import ImuModel
from dqdrake.platform import rate_gyros, vicon
from dqdrake.platform.sensors import ViconConfig
from dqdrake.sensors import RigidBodyImu, sampling
from dqdrake.sensors.sampling import sample_count, sample_noise

RECORDED = Path(__file__).parent / "data" / "sensor_outputs_5ddfc47.npz"


@pytest.fixture
def draws(monkeypatch):
    """The seeds (seed, stream, k) of every generator made while it is in use (the noise's and
    the random dropouts', ``sampling.noise_generator``), from empty block caches."""
    seeds = []
    noise_generator = sampling.noise_generator

    def recording_noise(*seed):
        seeds.append(seed)
        return noise_generator(*seed)

    monkeypatch.setattr(sampling, "noise_generator", recording_noise)
    sampling._normal_block.cache_clear()
    sampling._uniform_block.cache_clear()
    yield seeds
    sampling._normal_block.cache_clear()
    sampling._uniform_block.cache_clear()


def blocks(seeds) -> set:
    """The blocks (seed, stream, k // 128) of generator seeds."""
    return {(seed, stream, k // 128) for seed, stream, k in seeds}


def test_outputs_are_those_of_5ddfc47():
    # Three runs from fresh default contexts of one diagram (at t = 0, between instants, at an
    # instant): read before and after the instants' updates and in between, by holds, loggers
    # and integrators. To 1e-12, relative and absolute (a sample index k differs by 1 or more,
    # a redrawn or misplaced sample by the noise's sigma): numpy releases differ in the last
    # bits of their arithmetic (numpy 2.4.6 by up to 2e-15).
    recorded = np.load(RECORDED)
    now = sensor_bench.record()
    assert sorted(now) == sorted(recorded.files)
    differ = [
        name
        for name in recorded.files
        if now[name].shape != recorded[name].shape
        or not np.allclose(now[name], recorded[name], rtol=1e-12, atol=1e-12, equal_nan=True)
    ]
    assert not differ, differ


def test_each_samples_generator_is_made_once_with_its_blocks(draws):
    # Every generator once; the noise of exactly the blocks of the samples taken, and a
    # sensor's dropout stream only with random dropouts. A second run makes none.
    diagram, logs = sensor_bench.build()
    t_0 = 0.1237
    first = sensor_bench.run(diagram, logs, t_0)
    counts = Counter(draws)
    assert counts and max(counts.values()) == 1
    assert all(
        len({k for s, st, k in draws if (s, st, k // 128) == b}) == 128 for b in blocks(draws)
    )
    sampled = [diagram.GetSubsystemByName(n) for n in ("gyros", "imu", "vicon", "vision", "body")]
    for sensor in sampled:
        rate = sensor._rate
        first_k = sample_count(t_0, rate) + 1  # t_0 is no sample instant of these rates
        last_k = sample_count(t_0 + sensor_bench.DURATION - 1e-12, rate)
        taken = {(sensor._seed, sensor._stream, k // 128) for k in range(first_k, last_k + 1)}
        assert {b for b in blocks(draws) if b[:2] == (sensor._seed, sensor._stream)} == taken
        dropouts = {b for b in blocks(draws) if b[:2] == (sensor._seed, sensor._stream + 7919)}
        assert bool(dropouts) == (sensor._p_drop > 0.0)
    draws.clear()
    again = sensor_bench.run(diagram, logs, t_0)
    assert draws == []
    assert all(np.array_equal(again[name], first[name], equal_nan=True) for name in first)


def test_a_context_without_initialization_samples_with_the_same_values(draws):
    sensor = rate_gyros(seed=2, dropout_probability=0.3)
    context = sensor.CreateDefaultContext()
    sensor.get_input_port().FixValue(context, [0.1, 0.2, 0.3])
    for k in range(1, 40):
        context.SetTime((k - 1) / 100.0)
        z = sensor.get_output_port().Eval(context)
        if sensor.valid(k):
            assert z[0] == k
            np.testing.assert_array_equal(z[1:], sensor.measure(context, k))
        else:
            assert z[0] < k
    dropped = [k for k in range(1, 40) if not sensor.valid(k)]
    assert 5 < len(dropped) < 20
    assert blocks(draws) == {(2, 10, 0), (2, 10 + 7919, 0)}


def test_a_run_again_from_a_fresh_default_context_gives_the_same_samples():
    sensor = vicon(4, ViconConfig(rate_hz=50.0, dropout_probability=0.2))
    builder = DiagramBuilder()
    builder.AddSystem(sensor)
    pose = builder.AddSystem(ConstantVectorSource(dq_from_pose([1.0, 0, 0, 0], r_I=[1, 2, 3])))
    builder.Connect(pose.get_output_port(), sensor.get_input_port())
    log = LogVectorOutput(sensor.GetOutputPort("pose_measurement"), builder, 0.01)
    diagram = builder.Build()

    def run():
        simulator = Simulator(diagram)
        simulator.AdvanceTo(1.0)
        return log.FindLog(simulator.get_context()).data()

    first = run()
    sampling._normal_block.cache_clear()
    sampling._uniform_block.cache_clear()
    assert np.array_equal(run(), first)


def test_the_rigid_body_imu_draws_once_for_both_outputs(draws):
    sensor = RigidBodyImu(ImuModel(), 100.0, 1e-3, np.zeros(3), 1e-3, np.zeros(3), seed=1)
    context = sensor.CreateDefaultContext()
    pose = dq_from_pose([1.0, 0, 0, 0], r_I=[0, 0, 0])
    sensor.GetInputPort("pose").FixValue(context, pose)
    sensor.GetInputPort("dual_velocity").FixValue(context, np.zeros(6))
    sensor.GetInputPort("dual_acceleration").FixValue(context, np.zeros(6))
    context.SetTime(0.105)
    omega = sensor.GetOutputPort("gyro_measurement").Eval(context)
    n = sensor.GetOutputPort("specific_force_measurement").Eval(context)
    assert draws == [(1, 1, k) for k in range(128)]
    eta = np.random.default_rng((1, 1, 11)).normal(size=6) * 1e-3
    np.testing.assert_array_equal(omega, eta[:3])
    n_true = sensor.specific_force(pose, np.zeros(6), np.zeros(6))
    np.testing.assert_array_equal(n, n_true + eta[3:])


def test_a_sample_read_at_its_instant_is_formed_once_for_the_reader_and_the_event(monkeypatch):
    sensor = rate_gyros(seed=1)
    formed = []
    measure_with = sensor.measure_with
    monkeypatch.setattr(sensor, "measure_with", lambda *a: formed.append(a[1]) or measure_with(*a))
    builder = DiagramBuilder()
    builder.AddSystem(sensor)
    truth = builder.AddSystem(ConstantVectorSource([0.1, 0.2, 0.3]))
    builder.Connect(truth.get_output_port(), sensor.get_input_port())
    hold = builder.AddSystem(ZeroOrderHold(0.01, 4))  # a 100 Hz consumer
    builder.Connect(sensor.get_output_port(), hold.get_input_port())
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(0.5)
    assert formed == list(range(1, 51))


@pytest.mark.parametrize(
    "seed, stream, k",
    [(0, 0, 0), (1, 15, 1), (1, 15, 127), (1, 15, 128), (7, 13, 123_456),
     (2**32 - 1, 12, 2**32 - 1), (2**32, 3, 5), (12_345_678_901_234, 15, 7)],
)  # fmt: skip
def test_sample_noise_is_the_draw_of_the_generator_seeded_by_seed_stream_k(seed, stream, k):
    scale = np.array([1.0, 2.0, 0.5, 0.0])
    rng = np.random.default_rng((seed, stream, k))
    expected = rng.normal(size=4) * scale
    np.testing.assert_array_equal(sample_noise(seed, stream, k, scale), expected)
    uniform = np.random.default_rng((seed, stream, k)).random()
    assert sampling.sample_uniform(seed, stream, k) == uniform


def test_the_noise_generators_are_numpys_default_rng_of_seed_stream_k_bit_for_bit():
    # The hash of the seeds, computed a block at a time, against numpy's own: 3,000 random
    # (seed, stream, k), every state word and the draws.
    rng = np.random.default_rng(2026)
    for seed, stream, k in rng.integers(0, 2**32, size=(3000, 3)).tolist():
        if k % 3 == 0:
            k %= 1000
        ours, numpys = (
            sampling.noise_generator(seed, stream, k),
            np.random.default_rng((seed, stream, k)),
        )
        assert ours.bit_generator.state == numpys.bit_generator.state
        np.testing.assert_array_equal(ours.normal(size=3), numpys.normal(size=3))
