"""Closed loops of Chapters 3-5 (no ``kind:``): a rigid body or an orbiting chaser tracking a
reference, with the velocity-feedback, velocity-free or inertia-free law."""

from dqdrake.kinds.closed_loop.build import build_loop_diagram
from dqdrake.kinds.closed_loop.metrics import closed_loop_metrics
from dqdrake.kinds.closed_loop.schema import LOOP_KEYS, Scenario, required_keys_of, validate
from dqdrake.scenario.kinds import ScenarioKind, register_kind


# The outputs (plots, replay) import matplotlib and Meshcat helpers: only when they are written.
def write_outputs(*args, **kwargs):
    from dqdrake.kinds.closed_loop.outputs import write_outputs as outputs

    return outputs(*args, **kwargs)


CLOSED_LOOP = register_kind(
    ScenarioKind(
        name=None,
        schema=Scenario,
        required_keys=LOOP_KEYS,
        validate=validate,
        build_diagram=build_loop_diagram,
        metrics=closed_loop_metrics,
        write_outputs=write_outputs,
        required_keys_of=required_keys_of,
    )
)

__all__ = ["CLOSED_LOOP", "Scenario", "build_loop_diagram", "validate"]
