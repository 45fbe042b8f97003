"""What a kind's metrics and logged signals are: plain data declared beside each kind's code
(``<kind>/scenario/definitions.py``), read by the run report, ``log_units.json`` and the
documentation.

A name pattern is a metric's or a signal's name with ``{placeholder}`` fields (a branch
name, an axis, an iteration number) that the kind's :class:`Placeholder` entries define; a
name must match exactly one pattern of its kind. For a given scenario,
:meth:`Definitions.for_scenario` narrows the fields that name its parts (branches, filters,
controllers) to the names it gives.
"""

from __future__ import annotations

import dataclasses as dc
import re
from collections.abc import Callable, Mapping
from typing import Any


@dc.dataclass(frozen=True)
class Placeholder:
    """A ``{name}`` field of the patterns: the regular expression it stands for and what it
    is."""

    name: str
    regex: str
    meaning: str


@dc.dataclass(frozen=True)
class MetricDefinition:
    """One metric: how it is computed from the logs (formula), the frame its vectors are
    expressed in, the samples it is taken over (window) and its unit; ``only_when`` says
    under which configuration it is emitted (None: in every run of the kind)."""

    name_pattern: str
    formula: str
    frame: str
    window: str
    unit: str
    only_when: str | None = None


@dc.dataclass(frozen=True)
class SignalDefinition:
    """One logged array of ``log.npz``: what it holds, its unit (per column group ``[a:b]``
    where the columns differ), the frame it is expressed in; ``only_when`` as for metrics."""

    name_pattern: str
    quantity: str
    unit: str
    frame: str
    only_when: str | None = None


TIME = SignalDefinition("t", "the sample times of every log", "s", "the scenario's clock")

# The windows several kinds' metrics are taken over.
WHOLE_RUN = "every logged sample of the run"
FINAL = "the last logged sample"


@dc.dataclass(frozen=True)
class Definitions:
    """Every metric and every logged signal a kind can produce; ``values_of(scenario)``, the
    values a scenario gives some placeholders ({name: names}), if any."""

    placeholders: tuple[Placeholder, ...]
    metrics: tuple[MetricDefinition, ...]
    signals: tuple[SignalDefinition, ...]
    values_of: Callable[[Any], Mapping[str, tuple[str, ...]]] | None = None

    def for_scenario(self, scenario) -> Definitions:
        """These definitions with the placeholders of ``values_of`` matching only the values
        ``scenario`` gives them."""
        if self.values_of is None:
            return self
        values = self.values_of(scenario)
        placeholders = tuple(
            dc.replace(p, regex="|".join(re.escape(v) for v in values[p.name]))
            if p.name in values
            else p
            for p in self.placeholders
        )
        return dc.replace(self, placeholders=placeholders, values_of=None)

    def _regex(self, pattern: str) -> re.Pattern:
        fields = {p.name: p.regex for p in self.placeholders}
        parts = re.split(r"\{(\w+)\}", pattern)
        text = "".join(
            f"(?:{fields[part]})" if i % 2 else re.escape(part) for i, part in enumerate(parts)
        )
        return re.compile(text)

    def matching(self, name: str, entries) -> list:
        """The entries (metric or signal definitions) whose pattern matches ``name``."""
        return [d for d in entries if self._regex(d.name_pattern).fullmatch(name)]

    def metric(self, name: str) -> MetricDefinition | None:
        """The definition of metric ``name``; None unless exactly one matches."""
        found = self.matching(name, self.metrics)
        return found[0] if len(found) == 1 else None

    def signal(self, name: str) -> SignalDefinition | None:
        """The definition of logged array ``name`` (``t`` included); None unless exactly one
        matches."""
        found = self.matching(name, (TIME, *self.signals))
        return found[0] if len(found) == 1 else None

    def log_units(self, names) -> dict[str, dict[str, str] | None]:
        """``log_units.json`` of a log holding ``names``: per array its quantity, unit and
        frame (None for an array without a definition)."""
        units = {}
        for name in names:
            d = self.signal(name)
            units[name] = (
                None if d is None else {"quantity": d.quantity, "unit": d.unit, "frame": d.frame}
            )
        return units
