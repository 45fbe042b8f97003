"""Real-time factors of the platform's truth side, the references the closed loops are
measured against, each under a scenario's own plant step and integration:

- the bare plant: the MultibodyPlant (with its SceneGraph) alone, actuation fixed, no
  actuator, sensor or controller;
- the station: the PlatformStation (plant, valves, thrusters, VSCMG servo, the sensors the
  scenario's flight computer reads) fed as in the loop: fixed valve fractions (two valves
  cycling open, one closing inside each step) and gimbal-rate commands.

Run: python benchmarks/speed/platform_real_time_factor.py [--duration S] [--only SUBSTRING]
"""

from __future__ import annotations

import argparse
import inspect
import sys
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder

from dqdrake.platform import PlatformStation, make_platform_plant
from dqdrake.platform.initial_state import initial_plant_state
from dqdrake.platform.scenario.build import make_flight_computer
from dqdrake.scenario import load_scenario
from dqdrake.scenario.registry import kind_of
from dqdrake.scenario.simulation_config import simulator_config

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import advance_cpu_s

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def _simulator(system, context, scenario) -> Simulator:
    simulator = Simulator(system, context)
    ApplySimulatorConfig(simulator_config(scenario), simulator)
    simulator.Initialize()
    return simulator


def loop_simulator(scenario) -> Simulator:
    """The scenario's closed loop from its diagram's default context, as ``simulate`` runs it,
    initialized."""
    diagram = kind_of(scenario).build_diagram(scenario)
    return _simulator(diagram, diagram.CreateDefaultContext(), scenario)


def bare_plant_rtf(scenario, duration: float = 10.0) -> float:
    """The bare plant's real-time factor (:func:`bare_plant_simulator`)."""
    return duration / advance_cpu_s(bare_plant_simulator(scenario), duration)


def bare_plant_simulator(scenario) -> Simulator:
    """The scenario's MultibodyPlant alone at its initial state, integrated as the scenario
    integrates it, motor torques and forces zero, initialized."""
    builder = DiagramBuilder()
    integration = getattr(scenario, "plant_integration", "discrete")
    h = scenario.plant_time_step if integration == "discrete" else 0.0
    model = make_platform_plant(scenario.platform, scenario.configuration, h, builder,
                                r_CR_OI_I=scenario.initial_state.r_CR_OI_I)  # fmt: skip
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant = model.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositionsAndVelocities(
        plant_context, initial_plant_state(model, scenario.initial_state)
    )
    plant.get_actuation_input_port().FixValue(plant_context, np.zeros(plant.num_actuators()))
    context.SetTime(scenario.start_time)
    return _simulator(diagram, context, scenario)


def station_rtf(scenario, duration: float = 10.0) -> float:
    """The station's real-time factor (:func:`station_simulator`)."""
    return duration / advance_cpu_s(station_simulator(scenario), duration)


def station_simulator(scenario) -> Simulator:
    """The scenario's station fed fixed commands as the on-board computer sends them,
    initialized."""
    s = scenario
    # (An older checkout, timed for comparison, has no plant_integration: its plant is discrete.)
    integration = {"integration": s.plant_integration} if hasattr(s, "plant_integration") else {}
    # The sensors the scenario's flight computer reads (an older station builds every sensor).
    if "measurements" in inspect.signature(PlatformStation).parameters:
        integration["measurements"] = make_flight_computer(s).measurements
    station = PlatformStation(s.configuration, s.initial_state, s.sensors, s.platform,
                              s.plant_time_step, s.floor, s.thruster_health, seed=s.seed,
                              start_time=s.start_time, **integration)  # fmt: skip
    context = station.CreateDefaultContext()
    valves = np.zeros(12)
    valves[[0, 6, 9]] = [1.0, 1.0, 0.4]
    station.GetInputPort("valve_command").FixValue(context, valves)
    station.GetInputPort("gimbal_rate_command").FixValue(context, np.radians([10, -10, 10, 0]))
    station.GetInputPort("wheel_acceleration_command").FixValue(context, np.zeros(4))
    if station.HasInputPort("balance_mass_command"):  # the slides held where they start
        station.GetInputPort("balance_mass_command").FixValue(
            context, station.balance_mass_position_0
        )
    context.SetTime(s.start_time)
    return _simulator(station, context, scenario)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--only", default="", help="only scenarios whose name contains this")
    args = parser.parse_args()
    print(f"{'scenario':<58} {'bare plant':>10} {'station':>8} {'ratio':>6}")
    for path in sorted(SCENARIOS.glob(f"platform_*{args.only}*.yaml")):
        s = load_scenario(path)
        bare, station = bare_plant_rtf(s, args.duration), station_rtf(s, args.duration)
        print(f"{s.name:<58} {bare:10.1f} {station:8.1f} {station / bare:6.2f}")


if __name__ == "__main__":
    main()
