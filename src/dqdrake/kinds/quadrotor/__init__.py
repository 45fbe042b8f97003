"""The quadrotor manoeuvres of seed 001 (``kind: quadrotor``): :mod:`.schema` (the file),
:mod:`.build` (station + flight computer per controller, reference, loggers, run monitor),
:mod:`.metrics`, :mod:`.outputs` (plots and replay)."""

from dqdrake.kinds.quadrotor.build import build_diagram
from dqdrake.kinds.quadrotor.metrics import metrics
from dqdrake.kinds.quadrotor.schema import REQUIRED_KEYS, QuadrotorScenario, validate
from dqdrake.scenario.kinds import ScenarioKind, register_kind


# The outputs (plots, replay) import matplotlib and Meshcat helpers: only when they are written.
def write_outputs(*args, **kwargs):
    from dqdrake.kinds.quadrotor.outputs import write_outputs as outputs

    return outputs(*args, **kwargs)


QUADROTOR = register_kind(
    ScenarioKind(
        name="quadrotor",
        schema=QuadrotorScenario,
        required_keys=REQUIRED_KEYS,
        validate=validate,
        build_diagram=build_diagram,
        metrics=metrics,
        write_outputs=write_outputs,
    )
)
