"""Accuracy and cost of the platform plant's integration choices: the cluster's angular
momentum about CR over a long run with gravity off (3-DOF, the gimbals servoed at a constant
rate or free), for the discrete plant at several steps and the continuous plant under
fixed-step Runge-Kutta schemes, against the continuous plant at accuracy 1e-10.

Run: python benchmarks/studies/plant_integration.py [--duration S]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder

from dqdrake.platform import PlatformInitialState, PlatformParameters, PlatformPlant
from dqdrake.platform.multibody import CR_AT_REST
from dqdrake.systems import ConstantSource

PARAMS = PlatformParameters(g=0.0)
INITIAL = PlatformInitialState(
    omega_deg_s=np.array([1.0, -0.5, 1.5]),
    gamma_deg=np.array([10.0, -20.0, 30.0, 0.0]),
    Omega_rpm=np.array([1500.0, 1600.0, 1700.0, 1800.0]),
)
GIMBAL_RATE = np.radians([5.0, -6.0, 7.0, 0.0])  # rad/s, above the 4 deg/s deadzone


def run(time_step: float, integration: str, config: SimulatorConfig, duration: float,
        servo: bool):  # fmt: skip
    builder = DiagramBuilder()
    platform = builder.AddSystem(
        PlatformPlant(PARAMS, "3dof", time_step, initial_state=INITIAL, integration=integration)
    )
    closed = builder.AddSystem(ConstantSource(np.zeros(12)))
    builder.Connect(closed.get_output_port(), platform.GetInputPort("valve_command"))
    if servo:
        rate = builder.AddSystem(ConstantSource(GIMBAL_RATE))
        builder.Connect(rate.get_output_port(), platform.GetInputPort("gimbal_rate_command"))
    diagram = builder.Build()
    plant = platform.model.plant
    simulator = Simulator(diagram)
    ApplySimulatorConfig(config, simulator)
    context = simulator.get_mutable_context()
    if not servo:
        # Free gimbals and wheels: no motor torque at all.
        plant.get_actuation_input_port().FixValue(
            plant.GetMyMutableContextFromRoot(context), np.zeros(plant.num_actuators())
        )
    simulator.Initialize()
    plant_context = plant.GetMyContextFromRoot(context)
    CR = np.array(CR_AT_REST)
    h0 = plant.CalcSpatialMomentumInWorldAboutPoint(plant_context, CR).rotational().copy()
    start = time.process_time()
    simulator.AdvanceTo(duration)
    cpu = time.process_time() - start
    h1 = plant.CalcSpatialMomentumInWorldAboutPoint(plant_context, CR).rotational()
    x = plant.GetPositionsAndVelocities(plant_context).copy()
    gamma = platform.GetOutputPort("gamma").Eval(platform.GetMyContextFromRoot(context))
    turned = np.degrees(np.abs(gamma - np.radians(INITIAL.gamma_deg))).max()
    return np.linalg.norm(h1 - h0) / np.linalg.norm(h0), x, duration / cpu, turned


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=200.0)
    args = parser.parse_args()
    reference = SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-10,
                                max_step_size=0.01, use_error_control=True)  # fmt: skip
    cases = [("continuous, RK5, accuracy 1e-10", 0.0, "continuous", reference)]
    for h in (1e-3, 2e-3):
        cases.append((f"discrete (SAP), {1e3 * h:g} ms", h, "discrete", SimulatorConfig()))
    for scheme, steps in (("runge_kutta2", (2e-3, 5e-3)), ("runge_kutta3", (2e-3,))):
        for h in steps:
            config = SimulatorConfig(integration_scheme=scheme, max_step_size=h,
                                     use_error_control=False)  # fmt: skip
            name = f"continuous, fixed-step {scheme}, {1e3 * h:g} ms"
            cases.append((name, h, "continuous", config))
    for servo in (True, False):
        print(f"\n{'servoed gimbals' if servo else 'free gimbals'}, {args.duration:g} s")
        print(f"{'plant integration':<44} {'|dH|/|H|':>10} {'|dx|inf':>10} {'RTF':>7} "
              f"{'gimbal turn [deg]':>17}")  # fmt: skip
        x_ref = None
        for name, h, integration, config in cases:
            drift, x, rtf, turned = run(h, integration, config, args.duration, servo)
            x_ref = x if x_ref is None else x_ref
            print(f"{name:<44} {drift:10.2e} {np.abs(x - x_ref).max():10.2e} {rtf:7.1f} "
                  f"{turned:17.1f}", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
