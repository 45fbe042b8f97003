"""Campaign files: what a Monte Carlo campaign runs (parsing needs no Drake; the checks
import the scenario kinds on first use).

A campaign YAML (see ``campaigns/``) has the keys

- ``scenario``: a scenario YAML (relative paths: from the campaign file's folder);
- ``runs``: how many runs (>= 1); ``base_seed``: the integer every per-run seed and draw
  derives from (default 0); ``duration``: a shortened run [s] (default: the scenario's);
- ``name``, ``description`` (optional; the name defaults to the file's stem);
- ``overrides``: {dotted path: value}, fixed changes to the scenario before the draws;
- ``dispersions``: a list of entries (:mod:`dqdrake.montecarlo.dispersion`), each with
  ``path`` or ``paths`` and one of ``normal_sigma``, ``uniform_half_width``, ``failure``, and
  ``operation`` (add, multiply or rotate);
- ``nees``: optional, ``{settle: s}``: each run also reduces the DQ-MEKF's pose NEES series
  (a scenario whose estimator is the DQ-MEKF); ``settle`` [s]: the band fraction is also
  reported for samples from there on.

A plain scenario YAML is a campaign too (:func:`campaign_from_scenario`): runs that differ
only in their seeds.

Output: a frozen :class:`Campaign` holding the scenario's text (so that workers elsewhere need
no file), and its :meth:`Campaign.fingerprint`, which names everything a run's result
depends on (not ``runs``: a campaign can be extended).

:func:`parse_campaign` checks the campaign's own keys without Drake; :func:`load_campaign`
also reads the file as Drake does (YAML 1.2 numbers, no duplicate keys) and runs
:func:`check_campaign`: the scenario with the overrides and the duration, and with every value
each dispersion can draw (each failure choice, the ends of each range), passes the scenario's
validation, or the error names the campaign field and the value before any run starts.
"""

from __future__ import annotations

import copy
import dataclasses as dc
import hashlib
import json
import math
import os
from pathlib import Path

from dqdrake.montecarlo.dispersion import (
    Dispersion,
    DispersionError,
    Failure,
    apply_override,
    apply_values,
    draw_dispersions,
    support_values,
)

CAMPAIGN_KEYS = ("name", "description", "scenario", "runs", "base_seed", "duration",
                 "overrides", "dispersions", "nees")  # fmt: skip
ENTRY_KEYS = ("path", "paths", "normal_sigma", "uniform_half_width", "failure", "operation")
FAILURE_KEYS = ("probability", "choices", "value")


class CampaignError(ValueError):
    """A campaign file that cannot run; the message names the file and the key."""


@dc.dataclass(frozen=True)
class NeesStudy:
    settle: float = 0.0
    confidence: float = 0.95


@dc.dataclass(frozen=True)
class Campaign:
    name: str
    scenario_path: str
    scenario_text: str
    runs: int
    base_seed: int = 0
    duration: float | None = None
    overrides: tuple[tuple[str, object], ...] = ()
    dispersions: tuple[Dispersion, ...] = ()
    nees: NeesStudy | None = None
    description: str = ""
    source: str = ""  # the campaign file, named in errors

    def fingerprint(self) -> str:
        """A hash of everything the runs' results depend on (the scenario text, overrides,
        dispersions, base seed, duration, NEES study), not of ``runs`` or the name."""
        content = {
            "scenario_text": self.scenario_text,
            "base_seed": self.base_seed,
            "duration": self.duration,
            "overrides": [list(o) for o in self.overrides],
            "dispersions": [_entry_dict(d) for d in self.dispersions],
            "nees": dc.asdict(self.nees) if self.nees else None,
        }
        text = json.dumps(content, sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def describe(self) -> dict:
        return {
            "name": self.name,
            "description": self.description,
            "scenario": self.scenario_path,
            "runs": self.runs,
            "base_seed": self.base_seed,
            "duration": self.duration,
            "overrides": dict(self.overrides),
            "dispersions": [_entry_dict(d) for d in self.dispersions],
            "nees": dc.asdict(self.nees) if self.nees else None,
            "fingerprint": self.fingerprint(),
        }


# A campaign that could never finish (each run is at least a second of work).
MAX_RUNS = 1_000_000


def _entry_dict(d: Dispersion) -> dict:
    out = {"paths": list(d.paths), "operation": d.operation}
    for name in ("normal_sigma", "uniform_half_width"):
        if getattr(d, name) is not None:
            out[name] = getattr(d, name)
    if d.failure is not None:
        out["failure"] = dc.asdict(d.failure)
    return out


def _is_int(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _reject_unknown_keys(raw: dict, allowed, where: str) -> None:
    unknown = sorted(set(raw) - set(allowed))
    if unknown:
        raise CampaignError(
            f"{where}: unknown key(s) {', '.join(unknown)}; expected: {', '.join(allowed)}"
        )


def _parse_entry(raw, where: str) -> Dispersion:
    if not isinstance(raw, dict):
        raise CampaignError(f"{where} must be a mapping with path (or paths) and a draw")
    _reject_unknown_keys(raw, ENTRY_KEYS, where)
    if ("path" in raw) == ("paths" in raw):
        raise CampaignError(f"{where}: give path (one field) or paths (a list), not both")
    paths = [raw["path"]] if "path" in raw else raw["paths"]
    if not isinstance(paths, list) or not paths or not all(isinstance(p, str) for p in paths):
        raise CampaignError(f"{where}: paths must be a non-empty list of dotted field names")
    failure = None
    if "failure" in raw:
        f = raw["failure"]
        if not isinstance(f, dict) or not isinstance(f.get("probability"), (int, float)):
            raise CampaignError(f"{where}.failure must be a mapping with a probability")
        unknown = sorted(set(f) - set(FAILURE_KEYS))
        if unknown or "probability" not in f:
            raise CampaignError(
                f"{where}.failure needs probability (and optionally choices, value); "
                f"unknown: {', '.join(unknown) or 'none'}"
            )
        choices = f.get("choices", [])
        if not isinstance(choices, list) or not all(_is_int(c) for c in choices):
            raise CampaignError(f"{where}.failure.choices must be a list of element indices")
        value = f.get("value", 0.0)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise CampaignError(f"{where}.failure.value must be a number, got {value!r}")
        failure = Failure(float(f["probability"]), float(value), tuple(choices))
    try:
        return Dispersion(
            paths=tuple(paths),
            normal_sigma=raw.get("normal_sigma"),
            uniform_half_width=raw.get("uniform_half_width"),
            failure=failure,
            operation=raw.get("operation", "add"),
        )
    except (DispersionError, TypeError, ValueError) as error:
        raise CampaignError(f"{where}: {error}") from None


def parse_campaign(raw, source: str, folder: Path) -> Campaign:
    """A :class:`Campaign` from the mapping of a campaign file (``source`` names it in
    errors; ``folder`` resolves a relative scenario path)."""
    if not isinstance(raw, dict):
        raise CampaignError(f"{source}: a campaign file is a mapping of {', '.join(CAMPAIGN_KEYS)}")
    _reject_unknown_keys(raw, CAMPAIGN_KEYS, source)
    for key in ("scenario", "runs"):
        if key not in raw:
            raise CampaignError(f"{source}: missing required key {key}")
    if not isinstance(raw["scenario"], str):
        raise CampaignError(f"{source}: scenario must be the path of a scenario YAML file")
    scenario = Path(raw["scenario"])
    scenario = Path(os.path.normpath(scenario if scenario.is_absolute() else folder / scenario))
    if not scenario.is_file():
        raise CampaignError(f"{source}: scenario: no file at {scenario}")
    runs, base_seed = raw["runs"], raw.get("base_seed", 0)
    if not _is_int(runs) or not 1 <= runs <= MAX_RUNS:
        raise CampaignError(
            f"{source}: runs must be an integer from 1 to {MAX_RUNS:,}, got {runs!r}"
        )
    if not _is_int(base_seed) or base_seed < 0:
        raise CampaignError(
            f"{source}: base_seed must be a non-negative integer, got {base_seed!r}"
        )
    duration = raw.get("duration")
    if duration is not None and (
        isinstance(duration, bool)
        or not isinstance(duration, (int, float))
        or not 0.0 < duration < math.inf
    ):
        raise CampaignError(
            f"{source}: duration must be a positive finite number of seconds, got {duration!r}"
        )
    overrides = raw.get("overrides") or {}
    if not isinstance(overrides, dict) or not all(isinstance(k, str) for k in overrides):
        raise CampaignError(f"{source}: overrides must map dotted field paths to values")
    entries = raw.get("dispersions") or []
    if not isinstance(entries, list):
        raise CampaignError(f"{source}: dispersions must be a list of entries")
    dispersions = tuple(
        _parse_entry(e, f"{source}: dispersions[{i}]") for i, e in enumerate(entries)
    )
    nees = raw.get("nees")
    if nees is not None:
        if not isinstance(nees, dict) or set(nees) - {"settle", "confidence"}:
            raise CampaignError(f"{source}: nees must be a mapping with settle and confidence")
        try:
            nees = NeesStudy(float(nees.get("settle", 0.0)), float(nees.get("confidence", 0.95)))
        except (TypeError, ValueError):
            raise CampaignError(
                f"{source}: nees.settle and nees.confidence must be numbers"
            ) from None
        if not (nees.settle >= 0.0 and 0.0 < nees.confidence < 1.0):
            raise CampaignError(f"{source}: need nees.settle >= 0 and 0 < nees.confidence < 1")
    from dqdrake.config import ConfigError
    from dqdrake.scenario.yaml_text import read_text

    try:
        scenario_text = read_text(scenario)
    except ConfigError as error:
        raise CampaignError(f"{source}: scenario: {error}") from None
    return Campaign(
        name=str(raw.get("name") or Path(source).stem),
        description=str(raw.get("description", "")),
        scenario_path=str(scenario),
        scenario_text=scenario_text,
        runs=runs,
        base_seed=base_seed,
        duration=None if duration is None else float(duration),
        overrides=tuple(overrides.items()),
        dispersions=dispersions,
        nees=nees,
        source=source,
    )


def _where(campaign: Campaign) -> str:
    return campaign.source or campaign.name


_NOMINAL: dict = {}  # the last campaign's nominal scenario, by fingerprint and source


def nominal_scenario(campaign: Campaign):
    """The campaign's scenario before the draws: its text parsed, the ``overrides`` and the
    ``duration`` (as ``simulation.duration``) applied, validated; errors name the campaign
    field. A fresh copy each call: the worker parses a campaign once, not once per run."""
    key = (campaign.fingerprint(), campaign.scenario_path)
    if key not in _NOMINAL:
        scenario = _parse_nominal(campaign)
        _NOMINAL.clear()
        _NOMINAL[key] = scenario
    return copy.deepcopy(_NOMINAL[key])


def _parse_nominal(campaign: Campaign):
    from dqdrake.config import ConfigError
    from dqdrake.scenario import parse_scenario
    from dqdrake.scenario.registry import kind_of

    where = _where(campaign)
    try:
        scenario = parse_scenario(campaign.scenario_text, campaign.scenario_path)
    except ConfigError as error:
        raise CampaignError(f"{where}: scenario: {error}") from None
    kind = kind_of(scenario)
    if campaign.overrides:
        try:
            for path, value in campaign.overrides:
                apply_override(scenario, path, value)
            kind.validate(scenario)
        except (ConfigError, DispersionError) as error:
            raise CampaignError(f"{where}: overrides: {error}") from None
    if campaign.duration is not None:
        scenario.simulation.duration = campaign.duration
        try:
            kind.validate(scenario)
        except ConfigError as error:
            raise CampaignError(f"{where}: duration {campaign.duration:g}: {error}") from None
    return scenario


def check_campaign(campaign: Campaign) -> None:
    """Refuses a campaign a run of which could fail on its input: the nominal scenario
    (:func:`nominal_scenario`), then each dispersion entry alone at every value it can draw
    (:func:`~dqdrake.montecarlo.dispersion.support_values`) applied to it and validated, then
    all entries together (run 0's draws). The error names ``dispersions[j]`` and the value."""
    from dqdrake.config import ConfigError
    from dqdrake.scenario.registry import kind_of

    where = _where(campaign)
    nominal = nominal_scenario(campaign)
    kind = kind_of(nominal)
    for j, d in enumerate(campaign.dispersions):
        entry = f"{where}: dispersions[{j}] ({', '.join(d.paths)})"
        try:
            support = support_values(nominal, d)
        except DispersionError as error:
            raise CampaignError(f"{entry}: {error}") from None
        for drawn, values in support:
            scenario = copy.deepcopy(nominal)
            try:
                kind.validate(apply_values(scenario, values))
            except (ConfigError, DispersionError) as error:
                raise CampaignError(f"{entry}, {drawn}: {error}") from None
    try:
        values = draw_dispersions(nominal, list(campaign.dispersions), campaign.base_seed, 0)
        kind.validate(apply_values(copy.deepcopy(nominal), values))
    except (ConfigError, DispersionError) as error:
        raise CampaignError(f"{where}: dispersions (run 0's draws together): {error}") from None


def _read_yaml(path: Path):
    """The file's YAML as Drake reads it (YAML 1.2 numbers, ``!Tag`` mappings kept); a
    syntax error or a duplicate key names the file and the line."""
    from dqdrake.config import ConfigError
    from dqdrake.scenario.yaml_text import load_yaml, read_text

    try:
        return load_yaml(read_text(path), str(path))
    except ConfigError as error:
        raise CampaignError(str(error)) from None


def is_campaign_file(path: str | Path) -> bool:
    """A campaign file has a top-level ``scenario:`` key (scenario files never do)."""
    raw = _read_yaml(Path(path))
    return isinstance(raw, dict) and "scenario" in raw


def load_campaign(path: str | Path) -> Campaign:
    """A campaign file, or a scenario file as a seeds-only campaign of one run; checked
    (:func:`check_campaign`)."""
    path = Path(path)
    if not path.is_file():
        raise CampaignError(f"no campaign or scenario file at {path}")
    raw = _read_yaml(path)
    if not (isinstance(raw, dict) and "scenario" in raw):
        return campaign_from_scenario(path, runs=1)
    campaign = parse_campaign(raw, str(path), path.parent)
    check_campaign(campaign)
    return campaign


def campaign_from_scenario(path: str | Path, runs: int, base_seed: int = 0) -> Campaign:
    """Runs of a scenario file that differ only in their seeds; checked."""
    path = Path(path)
    campaign = parse_campaign(
        {"scenario": str(path.resolve()), "runs": runs, "base_seed": base_seed},
        str(path),
        path.parent,
    )
    check_campaign(campaign)
    return campaign
