"""The quadrotor manoeuvres of the second seed (``kind: quadrotor``): :mod:`.schema` (the
file), :mod:`.build` (station + flight computer per controller, reference, loggers, run monitor),
:mod:`.metrics`, :mod:`.outputs` (plots and replay)."""

from dqdrake.quadrotor.scenario.build import build_diagram
from dqdrake.quadrotor.scenario.definitions import DEFINITIONS
from dqdrake.quadrotor.scenario.metrics import metrics
from dqdrake.quadrotor.scenario.schema import REQUIRED_KEYS, QuadrotorScenario, validate
from dqdrake.scenario.registry import ScenarioKind, imported_when_called

QUADROTOR = ScenarioKind(
    name="quadrotor",
    schema=QuadrotorScenario,
    required_keys=REQUIRED_KEYS,
    validate=validate,
    build_diagram=build_diagram,
    metrics=metrics,
    write_outputs=imported_when_called("dqdrake.quadrotor.scenario.outputs", "write_outputs"),
    definitions=DEFINITIONS,
)
