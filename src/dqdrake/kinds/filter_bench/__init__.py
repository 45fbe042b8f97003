"""Filter benches (``kind: filter_bench``): several pose filters on one simulated truth and
one sensor stream (§4.6)."""

from dqdrake.kinds.filter_bench.build import build_bench_diagram
from dqdrake.kinds.filter_bench.metrics import bench_metrics
from dqdrake.kinds.filter_bench.schema import REQUIRED_KEYS, FilterBench, validate_bench
from dqdrake.scenario.kinds import ScenarioKind, register_kind


# The outputs (plots, replay) import matplotlib and Meshcat helpers: only when they are written.
def bench_report(*args, **kwargs):
    from dqdrake.kinds.filter_bench.outputs import bench_report as outputs

    return outputs(*args, **kwargs)


def write_outputs(*args, **kwargs):
    from dqdrake.kinds.filter_bench.outputs import write_outputs as outputs

    return outputs(*args, **kwargs)


FILTER_BENCH = register_kind(
    ScenarioKind(
        name="filter_bench",
        schema=FilterBench,
        required_keys=REQUIRED_KEYS,
        validate=validate_bench,
        build_diagram=build_bench_diagram,
        metrics=bench_metrics,
        write_outputs=write_outputs,
        report=bench_report,
    )
)

__all__ = ["FILTER_BENCH", "FilterBench", "build_bench_diagram", "validate_bench"]
