"""Filter benches (``kind: filter_bench``): several pose filters on one simulated truth and
one sensor stream (§4.6)."""

from dqdrake.filter_bench.scenario.build import build_bench_diagram
from dqdrake.filter_bench.scenario.metrics import bench_metrics
from dqdrake.filter_bench.scenario.schema import REQUIRED_KEYS, FilterBench, validate_bench
from dqdrake.scenario.registry import ScenarioKind


# The outputs (plots, replay) import matplotlib and Meshcat helpers: only when they are written.
def bench_report(*args, **kwargs):
    from dqdrake.filter_bench.scenario.outputs import bench_report as outputs

    return outputs(*args, **kwargs)


def write_outputs(*args, **kwargs):
    from dqdrake.filter_bench.scenario.outputs import write_outputs as outputs

    return outputs(*args, **kwargs)


FILTER_BENCH = ScenarioKind(
    name="filter_bench",
    schema=FilterBench,
    required_keys=REQUIRED_KEYS,
    validate=validate_bench,
    build_diagram=build_bench_diagram,
    metrics=bench_metrics,
    write_outputs=write_outputs,
    report=bench_report,
)

__all__ = ["FILTER_BENCH", "FilterBench", "build_bench_diagram", "validate_bench"]
