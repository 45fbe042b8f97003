"""Automatic mass balancing of the upper stage (``kind: balancing``): the 3-DOF station with
balance slides driven by the on-board balancing procedure."""

from dqdrake.platform.balancing.scenario.build import build_balancing_diagram
from dqdrake.platform.balancing.scenario.definitions import DEFINITIONS
from dqdrake.platform.balancing.scenario.metrics import balancing_metrics
from dqdrake.platform.balancing.scenario.schema import (
    REQUIRED_KEYS,
    BalancingScenario,
    validate_balancing,
)
from dqdrake.scenario.registry import ScenarioKind, imported_when_called

# The plots import matplotlib: only when they are written.


def balancing_report(*args, **kwargs):
    from dqdrake.platform.balancing.scenario.outputs import balancing_report as report

    return report(*args, **kwargs)


BALANCING = ScenarioKind(
    name="balancing",
    schema=BalancingScenario,
    required_keys=REQUIRED_KEYS,
    validate=validate_balancing,
    build_diagram=build_balancing_diagram,
    metrics=balancing_metrics,
    write_outputs=imported_when_called(
        "dqdrake.platform.balancing.scenario.outputs", "write_balancing_outputs"
    ),
    report=balancing_report,
    definitions=DEFINITIONS,
)

__all__ = ["BALANCING", "BalancingScenario", "build_balancing_diagram", "validate_balancing"]
