"""A bench of every sampled sensor on moving, discretely updated inputs, for comparing output
sequences across implementations (tests/sensors/test_sample_draws.py).

The inputs change at their own 400 Hz updates, so at a sample instant a sensor's input before
the instant's updates differs from the one after them. Each sensor output is read three ways:
by a ZeroOrderHold at 200 Hz and by a logger every 2.5 ms (both before the updates of an
instant, as a filter step reads it), and by an Integrator, whose error-controlled steps read it
at many times in between and, at each instant, after its updates.

``python tests/sensors/sensor_bench.py OUT.npz`` records the sequences of the dqdrake on the
path (tests/sensors/data/sensor_outputs_5ddfc47.npz: those of commit 5ddfc47, which drew each
sample's noise again at every evaluation).
"""

import sys

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import BasicVector, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Integrator, LogVectorOutput, ZeroOrderHold

from dqdrake.algebra import dq_from_pose, quat_exp
from dqdrake.estimation import ImuModel
from dqdrake.platform import rate_gyros, vicon, vision
from dqdrake.platform.sensors import ImuConfig, ImuSamples, ViconConfig, VisionConfig
from dqdrake.sensors import PoseSensor, RigidBodyImu

INPUT_PERIOD = 0.0025
READ_PERIOD = 0.005
LOG_PERIOD = 0.0025
INTEGRAL_LOG_PERIOD = 0.01
STARTS = (0.0, 0.1237, 0.2)  # at t = 0, between sample instants, at an instant of each rate
DURATION = 0.3


def motion(t: float) -> dict[str, np.ndarray]:
    """A tumbling, translating body: every input of the bench's sensors at time t."""
    theta = np.array([0.3 * np.sin(2.0 * t), -0.2 * np.cos(3.0 * t), 0.5 * t])
    q = quat_exp(theta)
    r = np.array([np.sin(t), 2.0 - t, -1.0 + 0.1 * t**2])
    omega = np.array([2.0 * np.cos(t), -np.sin(4.0 * t), 0.5])
    w = np.concatenate((omega, [0.1 * t, -0.2, 0.3 * np.cos(t)]))
    w_dot = np.concatenate(([-2.0 * np.sin(t), -4.0 * np.cos(4.0 * t), 0.0], [0.1, 0.0, -0.3]))
    return {
        "pose": dq_from_pose(q, r_I=r),
        "q": q,
        "omega": omega,
        "accel": np.array([0.2 * np.cos(5.0 * t), 0.1, -0.3 * np.sin(t)]),
        "w": w,
        "w_dot": w_dot,
    }


class Motion(LeafSystem):
    """The inputs of :func:`motion`, sampled at each ``INPUT_PERIOD`` update (and at t_0)."""

    def __init__(self) -> None:
        super().__init__()
        names = list(motion(0.0))
        self._sizes = [len(v) for v in motion(0.0).values()]
        self._x = self.DeclareDiscreteState(BasicVector(np.concatenate(list(motion(0.0).values()))))
        self.DeclarePeriodicDiscreteUpdateEvent(INPUT_PERIOD, 0.0, self._update)
        self.DeclareInitializationDiscreteUpdateEvent(self._update)
        offsets = np.cumsum([0, *self._sizes])
        for name, a, b in zip(names, offsets[:-1], offsets[1:], strict=True):
            self.DeclareVectorOutputPort(
                name,
                int(b - a),
                lambda context, out, a=a, b=b: out.SetFromVector(
                    context.get_discrete_state(self._x).get_value()[a:b]
                ),
                prerequisites_of_calc={self.discrete_state_ticket(self._x)},
            )

    def _update(self, context, state) -> None:
        x = np.concatenate(list(motion(context.get_time() + INPUT_PERIOD).values()))
        state.get_mutable_vector(self._x).SetFromVector(x)


def sensors() -> dict:
    """name: (sensor, {input port: motion output})."""
    target = dq_from_pose(quat_exp(np.array([0.0, 0.1, 0.4])), r_I=[1.0, -1.0, 0.5])
    imu_config = ImuConfig(
        gyro_bias_deg_s=np.array([0.5, -0.3, 0.1]),
        gyro_drift_deg_s2=np.array([0.01, 0.0, -0.02]),
        attitude_sigma=1e-3,
        misalignment_deg=np.array([0.5, -0.2, 0.1]),
    )
    imu = ImuModel(c=9.8, r_AB_B=np.array([0.113, -0.016, -0.089]))
    return {
        "gyros": (
            rate_gyros(3, dropout_probability=0.2, dropout_windows=[(0.12, 0.2)]),
            {"truth": "omega"},
        ),
        "imu": (
            ImuSamples(imu_config, 9.8, seed=4, stream=15),
            {"q_SI": "q", "omega_SI_S": "omega", "acceleration_A_S": "accel"},
        ),
        "vicon": (
            vicon(5, ViconConfig(rate_hz=50.0, dropout_probability=0.3)),
            {"pose": "pose"},
        ),
        "vision": (
            vision(6, VisionConfig(rate_hz=20.0, latency=0.02), target=target),
            {"pose": "pose"},
        ),
        "body": (
            PoseSensor(100.0, [1e-3, 2e-3, 3e-3, 4e-3], 2e-3, seed=7, position_frame="body"),
            {"pose": "pose"},
        ),
        "rigid_imu": (
            RigidBodyImu(imu, 100.0, 1e-3, np.array([0.01, 0, 0]), 2e-3, np.zeros(3), seed=8),
            {"pose": "pose", "dual_velocity": "w", "dual_acceleration": "w_dot"},
        ),
    }


def build():
    """The bench diagram and the names of its logs."""
    builder = DiagramBuilder()
    source = builder.AddNamedSystem("motion", Motion())
    logs = {}
    for name, (sensor, wiring) in sensors().items():
        builder.AddNamedSystem(name, sensor)
        for port, signal in wiring.items():
            builder.Connect(source.GetOutputPort(signal), sensor.GetInputPort(port))
        for i in range(sensor.num_output_ports()):
            port = sensor.get_output_port(i)
            hold = builder.AddSystem(ZeroOrderHold(READ_PERIOD, port.size()))
            builder.Connect(port, hold.get_input_port())
            logs[f"{name}.{port.get_name()}.read"] = LogVectorOutput(
                hold.get_output_port(), builder, READ_PERIOD
            )
            logs[f"{name}.{port.get_name()}.logged"] = LogVectorOutput(port, builder, LOG_PERIOD)
            integral = builder.AddSystem(Integrator(port.size()))
            builder.Connect(port, integral.get_input_port())
            logs[f"{name}.{port.get_name()}.integral"] = LogVectorOutput(
                integral.get_output_port(), builder, INTEGRAL_LOG_PERIOD
            )
    return builder.Build(), logs


def run(diagram, logs, t_0: float) -> dict[str, np.ndarray]:
    """Every log of a run from a fresh default context at t_0, for ``DURATION``."""
    context = diagram.CreateDefaultContext()
    context.SetTime(t_0)
    simulator = Simulator(diagram, context)
    simulator.Initialize()
    simulator.AdvanceTo(t_0 + DURATION)
    out = {}
    for name, logger in logs.items():
        log = logger.FindLog(context)
        out[name] = log.data()
        out[name + ".t"] = log.sample_times()
    return out


def record() -> dict[str, np.ndarray]:
    diagram, logs = build()
    return {
        f"{t_0}:{name}": value for t_0 in STARTS for name, value in run(diagram, logs, t_0).items()
    }


if __name__ == "__main__":
    np.savez_compressed(sys.argv[1], **record())
