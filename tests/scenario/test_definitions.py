"""Every metric and every logged array of a short run of each shipped scenario has exactly one
definition of its kind, and every definition of a kind is emitted by every run of it or says
when it is (``only_when``)."""

import re
from collections import defaultdict
from pathlib import Path

import pytest

from dqdrake.analysis.definitions import Definitions
from dqdrake.scenario import load_scenario, simulate
from dqdrake.scenario.registry import kind_of, registered_kinds

SCENARIOS = sorted((Path(__file__).parents[2] / "scenarios").glob("*.yaml"))
DURATION = 2.0
UNIT = re.compile(r"\S")


@pytest.fixture(scope="module")
def runs():
    """{kind name: [(scenario name, its definitions, metric names, log names)]}."""
    by_kind = defaultdict(list)
    for path in SCENARIOS:
        scenario = load_scenario(path)
        result = simulate(scenario, duration=DURATION)
        assert result.status == "completed", (path.name, result.reason)
        kind = kind_of(scenario)
        definitions = kind.definitions.for_scenario(scenario)
        by_kind[kind.name].append(
            (path.stem, definitions, set(result.metrics), {"t", *result.logs})
        )
    return by_kind


def shipped_kinds():
    kinds = registered_kinds()
    return sorted(k for k in kinds if kinds[k].schema.__module__.startswith("dqdrake."))


def test_every_shipped_kind_has_definitions_and_a_shipped_scenario(runs):
    assert set(runs) == set(shipped_kinds())
    for name in runs:
        assert isinstance(registered_kinds()[name].definitions, Definitions), name


def test_every_emitted_metric_has_exactly_one_definition(runs):
    for kind, kind_runs in runs.items():
        for scenario, definitions, metrics, _ in kind_runs:
            for name in sorted(metrics):
                found = definitions.matching(name, definitions.metrics)
                assert len(found) == 1, (kind, scenario, name, found)


def test_every_metric_definition_is_emitted_by_every_run_or_says_when(runs):
    for kind, kind_runs in runs.items():
        for scenario, definitions, metrics, _ in kind_runs:
            for d in definitions.metrics:
                if d.only_when is None:
                    assert any(definitions.matching(n, [d]) for n in metrics), (
                        kind, scenario, d.name_pattern, "not emitted and no only_when",
                    )  # fmt: skip


def test_every_logged_array_has_a_unit_and_a_frame(runs):
    for kind, kind_runs in runs.items():
        for scenario, definitions, _, logs in kind_runs:
            units = definitions.log_units(sorted(logs))
            for name, entry in units.items():
                assert entry is not None, (kind, scenario, name, "no definition")
                assert UNIT.search(entry["unit"]) and UNIT.search(entry["frame"]), name


def test_every_definition_has_a_formula_frame_window_and_unit():
    for name in shipped_kinds():
        definitions = registered_kinds()[name].definitions
        patterns = [d.name_pattern for d in definitions.metrics]
        assert len(patterns) == len(set(patterns)), name
        for d in definitions.metrics:
            for field in (d.formula, d.frame, d.window, d.unit):
                assert UNIT.search(field), (name, d)


# A metric name's unit suffix (before "_after_transient") and the unit its definition gives.
SUFFIX_UNITS = (
    ("_deg_s", "deg/s"), ("_mm_s", "mm/s"), ("_m_s", "m/s"), ("_n_m", "N m"), ("_n_s", "N s"),
    ("_kg_m2", "kg m^2"), ("_deg", "deg"), ("_cm", "cm"), ("_mm", "mm"), ("_um", "um"),
    ("_rpm", "rpm"), ("_kg", "kg"), ("_n", "N"), ("_m", "m"), ("_s", "s"),
)  # fmt: skip


def test_a_unit_in_a_metric_name_is_the_unit_of_its_definition():
    checked = 0
    for name in shipped_kinds():
        for d in registered_kinds()[name].definitions.metrics:
            stem = d.name_pattern.removesuffix("_after_transient")
            for suffix, unit in SUFFIX_UNITS:
                if stem.endswith(suffix):
                    assert d.unit == unit, (name, d.name_pattern, d.unit)
                    checked += 1
                    break
    assert checked > 60
