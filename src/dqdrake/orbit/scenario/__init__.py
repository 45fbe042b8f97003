"""The closed loops of Chapters 3-5 (``kind: orbit``): a rigid body in deep space or a chaser
in Earth orbit tracking a reference, with the velocity-feedback, velocity-free or inertia-free
law."""

from dqdrake.orbit.scenario.build import build_loop_diagram
from dqdrake.orbit.scenario.definitions import DEFINITIONS
from dqdrake.orbit.scenario.metrics import closed_loop_metrics
from dqdrake.orbit.scenario.schema import LOOP_KEYS, OrbitScenario, required_keys_of, validate
from dqdrake.scenario.registry import ScenarioKind, imported_when_called

ORBIT = ScenarioKind(
    name="orbit",
    schema=OrbitScenario,
    required_keys=LOOP_KEYS,
    validate=validate,
    build_diagram=build_loop_diagram,
    metrics=closed_loop_metrics,
    write_outputs=imported_when_called("dqdrake.orbit.scenario.outputs", "write_outputs"),
    required_keys_of=required_keys_of,
    definitions=DEFINITIONS,
)

__all__ = ["ORBIT", "OrbitScenario", "build_loop_diagram", "validate"]
