"""Filter benches (``kind: filter_bench``): several pose filters on one simulated truth and
one sensor stream (§4.6)."""

from dqdrake.scenario.bench import bench_metrics, build_bench_diagram
from dqdrake.scenario.kinds import ScenarioKind, register_kind
from dqdrake.scenario.registered import _bench_outputs, bench_report
from dqdrake.scenario.schema import FilterBench, validate_bench

FILTER_BENCH = register_kind(
    ScenarioKind(
        name="filter_bench",
        schema=FilterBench,
        required_keys=("kind", "name", "truth", "pose_sensor", "filters", "simulation"),
        validate=validate_bench,
        build_diagram=build_bench_diagram,
        metrics=bench_metrics,
        write_outputs=_bench_outputs,
        report=bench_report,
    )
)
