"""Automatic mass balancing of the upper stage (``kind: balancing``): the 3-DOF station with
balance slides driven by the on-board balancing procedure."""

from dqdrake.kinds.balancing.build import build_balancing_diagram
from dqdrake.kinds.balancing.metrics import balancing_metrics
from dqdrake.kinds.balancing.schema import REQUIRED_KEYS, BalancingScenario, validate_balancing
from dqdrake.scenario.kinds import ScenarioKind, register_kind


# The plots import matplotlib: only when they are written.
def write_balancing_outputs(*args, **kwargs):
    from dqdrake.kinds.balancing.outputs import write_balancing_outputs as outputs

    return outputs(*args, **kwargs)


def balancing_report(*args, **kwargs):
    from dqdrake.kinds.balancing.outputs import balancing_report as report

    return report(*args, **kwargs)


BALANCING = register_kind(
    ScenarioKind(
        name="balancing",
        schema=BalancingScenario,
        required_keys=REQUIRED_KEYS,
        validate=validate_balancing,
        build_diagram=build_balancing_diagram,
        metrics=balancing_metrics,
        write_outputs=write_balancing_outputs,
        report=balancing_report,
    )
)

__all__ = ["BALANCING", "BalancingScenario", "build_balancing_diagram", "validate_balancing"]
