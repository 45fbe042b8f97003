"""Runs that could never finish: a scenario whose duration, rates and steps ask for more events
than any machine can simulate is refused before its diagram is built.

Every field of the scenario (nested sections and arrays included) whose name ends in ``_hz`` is
a rate of events (a sample rate, or a frequency the integrator must resolve), and every one
ending in ``time_step``, ``period`` or ``max_step`` is a step between events; with the duration
they give the number of events the run needs.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np

from dqdrake.config import ConfigError

MAX_EVENTS = 1e9
MAX_LOG_SAMPLES = 1e8
_STEP_SUFFIXES = ("time_step", "period", "max_step")


def _scalar_fields(obj, path: str = ""):
    """(dotted path, value) of every int/float field of a dataclass tree (lists indexed)."""
    if dc.is_dataclass(obj) and not isinstance(obj, type):
        for field in dc.fields(obj):
            name = f"{path}.{field.name}" if path else field.name
            yield from _scalar_fields(getattr(obj, field.name), name)
    elif isinstance(obj, list):
        for i, item in enumerate(obj):
            yield from _scalar_fields(item, f"{path}[{i}]")
    elif isinstance(obj, np.ndarray) and obj.dtype.kind in "fi":
        for index, value in np.ndenumerate(obj):
            yield f"{path}[{', '.join(map(str, index))}]", float(value)
    elif isinstance(obj, (int, float, np.floating)) and not isinstance(obj, bool):
        yield path, float(obj)


def _events(name: str, value: float, duration: float) -> float | None:
    leaf = name.rsplit(".", 1)[-1].split("[", 1)[0]
    if leaf.endswith("_hz") and value > 0.0:
        return duration * value
    if leaf.endswith(_STEP_SUFFIXES) and value > 0.0:
        return duration / value
    return None


def check_run_length(scenario) -> None:
    """Refuse a scenario whose run needs more than ``MAX_EVENTS`` events of one rate or
    step, or more than ``MAX_LOG_SAMPLES`` logged samples; the error names the field."""
    duration = float(scenario.simulation.duration)
    log_samples = duration / scenario.simulation.log_period
    if log_samples > MAX_LOG_SAMPLES:
        raise ConfigError(
            f"simulation.log_period {scenario.simulation.log_period:g} s over "
            f"simulation.duration {duration:g} s is {log_samples:.3g} logged samples "
            f"(at most {MAX_LOG_SAMPLES:.0e}): shorten the run or lengthen the period"
        )
    for path, value in _scalar_fields(scenario):
        events = _events(path, value, duration)
        if events is not None and events > MAX_EVENTS:
            raise ConfigError(
                f"{path} = {value:g} over simulation.duration {duration:g} s is {events:.3g} "
                f"steps (at most {MAX_EVENTS:.0e}): the run could not finish"
            )
