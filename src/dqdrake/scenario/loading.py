"""Loading scenario files: key checks with full field paths, then ``yaml_load_typed``."""

from __future__ import annotations

import dataclasses as dc
import math
import typing
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_load_typed

from dqdrake.config import ConfigError
from dqdrake.scenario.registry import kind_named, registered_kinds
from dqdrake.scenario.yaml_text import Tagged, load_yaml, read_text


def _union_options(annotation) -> tuple[type, ...]:
    """The dataclasses of a tagged union (an Optional[X] is X, untagged, not a union)."""
    if typing.get_origin(annotation) is typing.Union:
        args = typing.get_args(annotation)
        if type(None) not in args:
            return tuple(a for a in args if dc.is_dataclass(a))
    return ()


def _optional_of(annotation):
    if typing.get_origin(annotation) is typing.Union:
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        if len(args) == 1:
            return args[0]
    return annotation


def _check_keys(data, schema: type, path: str) -> None:
    if not isinstance(data, dict):
        raise ConfigError(f"{path or 'scenario'} must be a mapping of {schema.__name__} fields")
    hints = typing.get_type_hints(schema)
    fields = {f.name for f in dc.fields(schema)}
    unknown = sorted(set(data) - fields)
    if unknown:
        where = path or "the scenario"
        raise ConfigError(
            f"unknown key {', '.join(repr(f'{path}.{k}' if path else k) for k in unknown)} in "
            f"{where} ({schema.__name__}); expected keys: {', '.join(sorted(fields))}"
        )
    for key, value in data.items():
        sub = f"{path}.{key}" if path else key
        if value is None:
            continue
        annotation = _optional_of(hints[key])
        options = _union_options(annotation)
        if options:
            names = [o.__name__ for o in options]
            if not isinstance(value, Tagged) or value.tag not in names:
                got = f"!{value.tag}" if isinstance(value, Tagged) else "an untagged value"
                raise ConfigError(
                    f"{sub} must be tagged with one of {', '.join('!' + n for n in names)}, "
                    f"got {got}"
                )
            _check_keys(value, options[names.index(value.tag)], sub)
        elif dc.is_dataclass(annotation):
            _check_keys(value, annotation, sub)
        elif typing.get_origin(annotation) is list:
            (item,) = typing.get_args(annotation)
            if not isinstance(value, list):
                raise ConfigError(f"{sub} must be a list of {item.__name__} mappings")
            for i, element in enumerate(value):
                _check_keys(element, item, f"{sub}[{i}]")
        elif annotation is np.ndarray:
            _check_array(value, sub)
        else:
            _check_scalar(value, annotation, sub)


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _check_finite(value, path: str) -> None:
    """Every number given in the file is finite (``.nan``, ``.inf`` are refused by name)."""
    if isinstance(value, dict):
        for key, item in value.items():
            _check_finite(item, f"{path}.{key}" if path else str(key))
    elif isinstance(value, list):
        for i, item in enumerate(value):
            _check_finite(item, f"{path}[{i}]")
    elif isinstance(value, float) and not math.isfinite(value):
        raise ConfigError(f"{path} must be a finite number, got {value}")


def _check_array(value, path: str) -> None:
    """A number, a list of numbers, or a rectangular list of such lists."""
    if _is_number(value):
        return
    if not isinstance(value, list) or not value:
        raise ConfigError(f"{path} must be a non-empty list of numbers, got {value!r}")
    if all(_is_number(v) for v in value):
        return
    if all(isinstance(v, list) and v and all(_is_number(x) for x in v) for v in value):
        if len({len(v) for v in value}) == 1:
            return
        raise ConfigError(
            f"{path} must be a rectangular matrix (rows of equal length), "
            f"got row lengths {[len(v) for v in value]}"
        )
    raise ConfigError(f"{path} must hold numbers only, got {value!r}")


_SCALARS = {
    float: ((int, float), "a number"),
    int: ((int,), "an integer"),
    str: ((str,), "a string"),
}


def _check_scalar(value, annotation, path: str) -> None:
    if annotation not in _SCALARS:
        return
    types, expected = _SCALARS[annotation]
    if isinstance(value, bool) or not isinstance(value, types):
        raise ConfigError(f"{path} must be {expected}, got {value!r}")


def parse_scenario(text: str, source: str = "<string>"):
    """A validated scenario from YAML text, an instance of the schema its ``kind:`` names (see
    :mod:`dqdrake.scenario.registry`); errors name ``source`` and the field."""
    raw = load_yaml(text, source)
    try:
        if not isinstance(raw, dict):
            raise ConfigError("a scenario file must be a mapping of fields (key: value lines)")
        if "kind" not in raw:
            raise ConfigError(
                f"missing required key kind (one of {', '.join(sorted(registered_kinds()))})"
            )
        kind = kind_named(raw["kind"])
        _check_keys(raw, kind.schema, "")
        _check_finite(raw, "")
        required = kind.required_keys_of(raw) if kind.required_keys_of else kind.required_keys
        missing = [k for k in required if k not in raw]
        if missing:
            raise ConfigError(f"missing required key(s) {', '.join(missing)}")
        try:
            scenario = yaml_load_typed(schema=kind.schema, data=text)
        except (RuntimeError, ValueError, TypeError) as error:
            raise ConfigError(str(error)) from None
        return kind.validate(scenario)
    except ConfigError as error:
        raise ConfigError(f"{source}: {error}") from None


def load_scenario(path: str | Path):
    """Load and validate a scenario file (see ``scenarios/`` for examples)."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"no scenario file at {path}")
    return parse_scenario(read_text(path), source=str(path))
