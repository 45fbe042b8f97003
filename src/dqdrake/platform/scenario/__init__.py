"""The platform experiments of seed §6.7 (``kind: platform``): the ASTROS station driven by
its flight computer, against a reference."""

from dqdrake.platform.scenario.build import build_platform_diagram
from dqdrake.platform.scenario.definitions import DEFINITIONS
from dqdrake.platform.scenario.metrics import platform_metrics
from dqdrake.platform.scenario.schema import REQUIRED_KEYS, PlatformScenario, validate_platform
from dqdrake.scenario.registry import ScenarioKind, imported_when_called

PLATFORM = ScenarioKind(
    name="platform",
    schema=PlatformScenario,
    required_keys=REQUIRED_KEYS,
    validate=validate_platform,
    build_diagram=build_platform_diagram,
    metrics=platform_metrics,
    write_outputs=imported_when_called(
        "dqdrake.platform.scenario.outputs", "write_platform_outputs"
    ),
    definitions=DEFINITIONS,
)
