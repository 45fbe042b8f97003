"""Closed loops of Chapters 3-5 (no ``kind:``): a rigid body or an orbiting chaser tracking a
reference, with the velocity-feedback, velocity-free or inertia-free law."""

from dqdrake.kinds.closed_loop.metrics import closed_loop_metrics
from dqdrake.scenario.builders import build_loop_diagram
from dqdrake.scenario.kinds import ScenarioKind, register_kind
from dqdrake.scenario.registered import _loop_outputs
from dqdrake.scenario.schema import Scenario, validate

LOOP_KEYS = ("name", "body", "initial_state", "reference", "controller", "simulation")

CLOSED_LOOP = register_kind(
    ScenarioKind(
        name=None,
        schema=Scenario,
        required_keys=LOOP_KEYS,
        validate=validate,
        build_diagram=build_loop_diagram,
        metrics=closed_loop_metrics,
        write_outputs=_loop_outputs,
        # Branches carry their own controllers.
        required_keys_of=lambda raw: tuple(
            k for k in LOOP_KEYS if not (k == "controller" and "branches" in raw)
        ),
    )
)
