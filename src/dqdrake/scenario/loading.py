"""Loading scenario files: key checks with full field paths, then ``yaml_load_typed``."""

from __future__ import annotations

import dataclasses as dc
import typing
from pathlib import Path

import numpy as np
import yaml
from pydrake.common.yaml import yaml_load_typed

from dqdrake.scenario.fields import ScenarioError
from dqdrake.scenario.kinds import kind_named


class _Tagged(dict):
    """A mapping that carried a YAML tag such as ``!VelocityFree``."""

    def __init__(self, tag: str, value) -> None:
        super().__init__(value or {})
        self.tag = tag


class _TagLoader(yaml.SafeLoader):
    pass


_TagLoader.add_multi_constructor(
    "!", lambda loader, suffix, node: _Tagged(suffix, loader.construct_mapping(node, deep=True))
)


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
        raise ScenarioError(f"{path or 'scenario'} must be a mapping of {schema.__name__} fields")
    hints = typing.get_type_hints(schema)
    fields = {f.name for f in dc.fields(schema)}
    unknown = sorted(set(data) - fields)
    if unknown:
        where = path or "the scenario"
        raise ScenarioError(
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
            if not isinstance(value, _Tagged) or value.tag not in names:
                got = f"!{value.tag}" if isinstance(value, _Tagged) else "an untagged value"
                raise ScenarioError(
                    f"{sub} must be tagged with one of {', '.join('!' + n for n in names)}, "
                    f"got {got}"
                )
            _check_keys(value, options[names.index(value.tag)], sub)
        elif dc.is_dataclass(annotation):
            _check_keys(value, annotation, sub)
        elif typing.get_origin(annotation) is list:
            (item,) = typing.get_args(annotation)
            if not isinstance(value, list):
                raise ScenarioError(f"{sub} must be a list of {item.__name__} mappings")
            for i, element in enumerate(value):
                _check_keys(element, item, f"{sub}[{i}]")
        elif annotation is np.ndarray:
            _check_array(value, sub)
        else:
            _check_scalar(value, annotation, sub)


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _check_array(value, path: str) -> None:
    """A number, a list of numbers, or a rectangular list of such lists."""
    if _is_number(value):
        return
    if not isinstance(value, list) or not value:
        raise ScenarioError(f"{path} must be a non-empty list of numbers, got {value!r}")
    if all(_is_number(v) for v in value):
        return
    if all(isinstance(v, list) and v and all(_is_number(x) for x in v) for v in value):
        if len({len(v) for v in value}) == 1:
            return
        raise ScenarioError(
            f"{path} must be a rectangular matrix (rows of equal length), "
            f"got row lengths {[len(v) for v in value]}"
        )
    raise ScenarioError(f"{path} must hold numbers only, got {value!r}")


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
        raise ScenarioError(f"{path} must be {expected}, got {value!r}")


def parse_scenario(text: str, source: str = "<string>"):
    """A validated scenario from YAML text: a closed-loop :class:`Scenario` when there is no
    ``kind:``, else the schema of that kind (see :mod:`dqdrake.scenario.kinds`); errors name
    ``source`` and the field."""
    try:
        raw = yaml.load(text, Loader=_TagLoader)
    except yaml.YAMLError as error:
        raise ScenarioError(f"{source}: not valid YAML: {error}") from None
    try:
        kind = kind_named(raw.get("kind") if isinstance(raw, dict) else None)
        _check_keys(raw, kind.schema, "")
        required = kind.required_keys_of(raw) if kind.required_keys_of else kind.required_keys
        missing = [k for k in required if k not in raw]
        if missing:
            raise ScenarioError(f"missing required key(s) {', '.join(missing)}")
        try:
            scenario = yaml_load_typed(schema=kind.schema, data=text)
        except (RuntimeError, ValueError, TypeError) as error:
            raise ScenarioError(str(error)) from None
        return kind.validate(scenario)
    except ScenarioError as error:
        raise ScenarioError(f"{source}: {error}") from None


def load_scenario(path: str | Path):
    """Load and validate a scenario file (see ``scenarios/`` for examples)."""
    path = Path(path)
    if not path.is_file():
        raise ScenarioError(f"no scenario file at {path}")
    return parse_scenario(path.read_text(), source=str(path))
