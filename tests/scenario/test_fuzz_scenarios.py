"""Fuzzing the shipped scenario files: random mutations (a number made NaN, infinite, huge,
negative, zero or a string; a key dropped, duplicated or misspelled) never give a traceback
or a hang. Each mutant is refused with a one-line ConfigError, or it runs (shortened) to
completion or to a stop with a reason."""

import dataclasses as dc
import random
import re
import signal
from contextlib import contextmanager
from pathlib import Path

import pytest
import yaml

from dqdrake.config import ConfigError
from dqdrake.scenario import parse_scenario, simulate
from dqdrake.scenario.yaml_text import Tagged, load_yaml

SCENARIOS = sorted((Path(__file__).parents[2] / "scenarios").glob("*.yaml"))
NUMBERS = [float("nan"), float("inf"), float("-inf"), 1.0e300, -1.0, 0.0, "abc"]
MUTANTS_PER_FILE = 12
RUNS_PER_FILE = 2  # of the mutants that load, how many are also simulated
RUN_SECONDS = 0.05
HANG_SECONDS = 120


class _Dumper(yaml.SafeDumper):
    pass


_Dumper.add_representer(
    Tagged, lambda dumper, value: dumper.represent_mapping(f"!{value.tag}", dict(value))
)


def _leaves(value, path=()):
    """Paths to every scalar or list-of-scalars element, and to every mapping key."""
    if isinstance(value, dict):
        for key, item in value.items():
            yield ("key", (*path, key))
            yield from _leaves(item, (*path, key))
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from _leaves(item, (*path, i))
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        yield ("number", path)


def _parent(raw, path):
    for step in path[:-1]:
        raw = raw[step]
    return raw


def _mutants(text: str, rng: random.Random):
    """(description, mutated text) pairs."""
    raw = load_yaml(text)
    targets = list(_leaves(raw))
    numbers = [p for kind, p in targets if kind == "number"]
    keys = [p for kind, p in targets if kind == "key"]
    lines = text.splitlines()
    key_lines = [i for i, line in enumerate(lines) if re.match(r"^\s*[A-Za-z_]\w*:\s*\S", line)]
    for _ in range(MUTANTS_PER_FILE):
        operation = rng.choice(["number", "number", "number", "drop", "misspell", "duplicate"])
        mutated = load_yaml(text)
        if operation == "number" and numbers:
            path = rng.choice(numbers)
            value = rng.choice(NUMBERS)
            _parent(mutated, path)[path[-1]] = value
            description = f"{'.'.join(map(str, path))} = {value!r}"
        elif operation in ("drop", "misspell") and keys:
            path = rng.choice(keys)
            parent = _parent(mutated, path)
            item = parent.pop(path[-1])
            if operation == "misspell":
                parent[f"{path[-1]}x"] = item
            description = f"{operation} {'.'.join(map(str, path))}"
        else:
            i = rng.choice(key_lines)
            duplicated = [*lines[: i + 1], lines[i], *lines[i + 1 :]]
            yield f"duplicate line {i + 1}", "\n".join(duplicated) + "\n"
            continue
        yield description, yaml.dump(mutated, Dumper=_Dumper, sort_keys=False)


@contextmanager
def _no_hang(seconds: int, what: str):
    def hang(signum, frame):
        raise AssertionError(f"{what}: no answer within {seconds} s")

    previous = signal.signal(signal.SIGALRM, hang)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_mutated_scenario_is_a_named_error_or_a_clean_run(path):
    rng = random.Random(path.stem)
    runs = 0
    for description, text in _mutants(path.read_text(), rng):
        what = f"{path.name}, {description}"
        with _no_hang(HANG_SECONDS, what):
            try:
                scenario = parse_scenario(text, source=path.name)
            except ConfigError as error:
                message = str(error)
                assert message.startswith(f"{path.name}: ") and "\n" not in message, what
                assert "Traceback" not in message, what
                continue
            if runs == RUNS_PER_FILE:
                continue
            runs += 1
            scenario.simulation = dc.replace(
                scenario.simulation, duration=min(RUN_SECONDS, scenario.simulation.duration)
            )
            result = simulate(scenario)
        assert result.status in ("completed", "stopped"), what
        assert (result.status == "stopped") == (result.reason is not None), what
