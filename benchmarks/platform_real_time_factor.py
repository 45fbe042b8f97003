"""Real-time factor of the platform plant with its servos and valves alone (no controller),
for each configuration and plant step: the reference the full platform scenarios are compared
with (our target: >= 10x real time for 5dof at 1 ms).

The VSCMGs hold the §6.7.1 initial state with gimbals 1-3 commanded at +-10 deg/s and two
valves open, so every part of the plant is working.

Run: python benchmarks/platform_real_time_factor.py [--duration S]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from pydrake.systems.analysis import Simulator

from dqdrake.platform import PlatformInitialState, PlatformPlant


def real_time_factor(configuration: str, time_step: float, duration: float) -> float:
    initial = PlatformInitialState(
        gamma_deg=np.array([183.25, 359.37, 124.90, 0.0]),
        Omega_rpm=np.array([1797.0, 1775.0, 1791.0, 0.0]),
    )
    platform = PlatformPlant(configuration=configuration, time_step=time_step,
                             initial_state=initial)  # fmt: skip
    context = platform.CreateDefaultContext()
    platform.GetInputPort("gimbal_rate_command").FixValue(context, np.radians([10, -10, 10, 0]))
    platform.GetInputPort("wheel_acceleration_command").FixValue(context, np.zeros(4))
    valves = np.zeros(12)
    valves[[0, 6]] = 1.0
    platform.GetInputPort("valve_command").FixValue(context, valves)
    simulator = Simulator(platform, context)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(duration)
    return duration / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0)
    args = parser.parse_args()
    for configuration in ("3dof", "5dof", "2+1dof"):
        for step in (1e-3, 2e-3):
            rtf = real_time_factor(configuration, step, args.duration)
            print(f"{configuration:>7} step {1e3 * step:.0f} ms: {rtf:6.1f}x real time")


if __name__ == "__main__":
    main()
