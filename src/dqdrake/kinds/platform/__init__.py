"""The platform experiments of seed §6.7 (``kind: platform``): the ASTROS station driven by
its flight computer, against a reference."""

from dqdrake.kinds.platform.build import build_platform_diagram
from dqdrake.kinds.platform.metrics import platform_metrics
from dqdrake.kinds.platform.schema import REQUIRED_KEYS, PlatformScenario, validate_platform
from dqdrake.scenario.kinds import ScenarioKind, register_kind


# The outputs (plots, replay) import matplotlib and Meshcat helpers: only when they are written.
def write_platform_outputs(*args, **kwargs):
    from dqdrake.kinds.platform.outputs import write_platform_outputs as outputs

    return outputs(*args, **kwargs)


PLATFORM = register_kind(
    ScenarioKind(
        name="platform",
        schema=PlatformScenario,
        required_keys=REQUIRED_KEYS,
        validate=validate_platform,
        build_diagram=build_platform_diagram,
        metrics=platform_metrics,
        write_outputs=write_platform_outputs,
    )
)
