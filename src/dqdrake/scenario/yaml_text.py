"""Reading YAML text as Drake's ``yaml_load_typed`` does: numbers of YAML 1.2 (``1e-8``, ``1e3``,
``.inf`` are floats; ``on``/``no`` are strings), no duplicate keys, and ``!Tag`` mappings kept
with their tag (Drake's tagged unions, e.g. ``!VelocityFree``).

PyYAML's ``SafeLoader`` follows YAML 1.1, which reads ``1e-8`` as a string and ``off`` as
False; the key and type checks that run before ``yaml_load_typed`` read the file with the
loader here, so they see what Drake sees.
"""

from __future__ import annotations

import re
from pathlib import Path

import yaml

from dqdrake.config import ConfigError


class Tagged(dict):
    """A mapping that carried a YAML tag such as ``!VelocityFree``."""

    def __init__(self, tag: str, value) -> None:
        super().__init__(value or {})
        self.tag = tag


class _Yaml12Loader(yaml.SafeLoader):
    """SafeLoader with the YAML 1.2 core schema's booleans, integers and floats."""


_RESOLVED_AS_1_2 = ("tag:yaml.org,2002:bool", "tag:yaml.org,2002:float", "tag:yaml.org,2002:int")
_Yaml12Loader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag not in _RESOLVED_AS_1_2]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF")
)
_Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:int",
    re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$"),
    list("-+0123456789"),
)
_Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
        r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"
    ),
    list("-+.0123456789"),
)


def _construct_int(loader, node) -> int:
    text = loader.construct_scalar(node)
    if text.startswith("0o"):
        return int(text[2:], 8)
    return int(text, 0) if text.startswith("0x") else int(text)


def _construct_float(loader, node) -> float:
    text = loader.construct_scalar(node).lower()
    sign = -1.0 if text.startswith("-") else 1.0
    body = text.lstrip("+-")
    if body == ".inf":
        return sign * float("inf")
    if body == ".nan":
        return float("nan")
    return float(text)


def _construct_mapping(loader, node, deep: bool = True) -> dict:
    seen: dict = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        if key in seen:
            raise ConfigError(
                f"duplicate key {key!r} at line {key_node.start_mark.line + 1} "
                f"(first at line {seen[key]})"
            )
        seen[key] = key_node.start_mark.line + 1
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


_Yaml12Loader.add_constructor("tag:yaml.org,2002:int", _construct_int)
_Yaml12Loader.add_constructor("tag:yaml.org,2002:float", _construct_float)
_Yaml12Loader.add_constructor(
    "tag:yaml.org,2002:map", lambda loader, node: _construct_mapping(loader, node)
)
_Yaml12Loader.add_multi_constructor(
    "!", lambda loader, suffix, node: Tagged(suffix, _construct_mapping(loader, node))
)


def read_text(path: Path) -> str:
    """The text of the file at ``path``; a file that is not UTF-8 text is a ConfigError naming
    the file and the first bad byte (a read error keeps its path: OSError.filename)."""
    data = Path(path).read_bytes()
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ConfigError(
            f"{path}: not UTF-8 text (byte 0x{data[error.start]:02x} at position {error.start}); "
            "save the file as UTF-8"
        ) from None


def load_yaml(text: str, source: str = "<string>"):
    """The Python value of YAML ``text`` (see the module docstring); a syntax error or a
    duplicate key is a :class:`ConfigError` naming ``source`` and the line."""
    try:
        return yaml.load(text, Loader=_Yaml12Loader)
    except ConfigError as error:
        raise ConfigError(f"{source}: {error}") from None
    except yaml.YAMLError as error:
        raise ConfigError(f"{source}: not valid YAML{_one_line(error)}") from None


def _one_line(error: yaml.YAMLError) -> str:
    """PyYAML's message on one line: where (line, column), the context and the problem (its
    own text quotes the offending lines under each other)."""
    mark = getattr(error, "problem_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    parts = [getattr(error, "context", None), getattr(error, "problem", None)]
    what = ", ".join(p for p in parts if p) or " ".join(str(error).split())
    return f"{where}: {what}"
