"""Filter benches (``kind: filter_bench``): several pose filters on one simulated truth and
one sensor stream (§4.6)."""

from dqdrake.filter_bench.scenario.build import build_bench_diagram
from dqdrake.filter_bench.scenario.definitions import DEFINITIONS
from dqdrake.filter_bench.scenario.metrics import bench_metrics
from dqdrake.filter_bench.scenario.schema import REQUIRED_KEYS, FilterBench, validate_bench
from dqdrake.scenario.registry import ScenarioKind, imported_when_called

FILTER_BENCH = ScenarioKind(
    name="filter_bench",
    schema=FilterBench,
    required_keys=REQUIRED_KEYS,
    validate=validate_bench,
    build_diagram=build_bench_diagram,
    metrics=bench_metrics,
    write_outputs=imported_when_called("dqdrake.filter_bench.scenario.outputs", "write_outputs"),
    report=imported_when_called("dqdrake.filter_bench.scenario.outputs", "bench_report"),
    definitions=DEFINITIONS,
)

__all__ = ["FILTER_BENCH", "FilterBench", "build_bench_diagram", "validate_bench"]
