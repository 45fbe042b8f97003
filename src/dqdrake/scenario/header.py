"""The fields every scenario starts with, whatever its kind: the kind, a name, a
description, the seed of every noise source, and the experiment's clock at the initial state.

A kind's schema is a dataclass that extends :class:`ScenarioHeader` (overriding ``kind``'s
default with its own name) with the configs of its models. (No
``from __future__ import annotations`` here: ``yaml_load_typed`` reads the real types.)
"""

import dataclasses as dc
import math
import re

from dqdrake.config import ConfigError

_FILE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")


@dc.dataclass
class ScenarioHeader:
    """kind: the ``kind:`` value; name: names the output folder ``results/<name>/``; seed: every
    noise source is seeded from it; start_time [s]: the experiment's clock at the initial state
    (the run ends at start_time + simulation.duration, and every time in the scenario is on
    this clock)."""

    kind: str = ""
    name: str = ""
    description: str = ""
    seed: int = 1
    start_time: float = 0.0

    def check_header(self, start_time_allowed: bool = True) -> None:
        """Raise ConfigError unless the header is well formed: the kind this schema is for, a
        name usable as a file name, a non-negative seed, a finite start time (0 where the kind's
        references start at 0: ``start_time_allowed`` false)."""
        kind = next(f.default for f in dc.fields(self) if f.name == "kind")
        if self.kind != kind:
            raise ConfigError(f"kind must be {kind}, got {self.kind!r}")
        if not isinstance(self.name, str) or not _FILE_NAME.fullmatch(self.name):
            raise ConfigError(
                "name must be a file name of letters, digits, '_', '-' and '.' not starting "
                f"with '.' (it names the output folder results/<name>/), got {self.name!r}"
            )
        if self.seed < 0:
            raise ConfigError(f"seed must be a non-negative integer, got {self.seed}")
        if not math.isfinite(self.start_time):
            raise ConfigError(f"start_time must be finite, got {self.start_time}")
        if not start_time_allowed and self.start_time != 0.0:
            raise ConfigError(
                f"start_time must be 0 for kind {kind} (its references start at t = 0), "
                f"got {self.start_time}"
            )
