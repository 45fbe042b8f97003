"""Dispersions of a scenario: per-run draws and their application to dotted field paths (no
Drake).

Inputs: a loaded scenario dataclass (any kind), a list of :class:`Dispersion` entries, the
campaign's ``base_seed`` and the run index.
Outputs: the per-run scenario seed (:func:`run_seed`), the drawn values
(:func:`draw_dispersions`, ``{path: value}``), the scenario with them applied
(:func:`apply_values`, in place), and the values at the edges of what an entry can draw
(:func:`support_values`: each failure choice, the ends of a range, +-3 sigma), which a
campaign validates before any run.

An entry names one field (``path``) or several sharing one draw (``paths``), e.g.
``initial_state.euler_deg`` or ``platform.thrust_factor``, and exactly one of:

- ``normal_sigma``: a draw N(0, sigma^2) per element (sigma a number or one per element);
- ``uniform_half_width``: a draw U(-w, w) per element;
- ``failure``: ``{probability: p, choices: [i, ...], value: v}``: with probability p, element
  i (chosen uniformly among ``choices``) is set to v (a flag of ``actuators.operational``, a
  per-thruster factor).

``operation`` (``add``, the default, ``multiply`` or ``rotate``) says what a normal or uniform
draw does: value + draw, value * (1 + draw) (a relative scale, e.g. of the sensor sigmas), or,
for a quaternion field [q0, q1, q2, q3], q ⊗ exp(δθ/2): a rotation by the drawn rotation
vector δθ (3 elements, rad, in the rotated frame), so the result stays a unit quaternion.

Determinism: entry j of run r draws from ``numpy.random.default_rng(SeedSequence([base_seed,
r], spawn_key=(j,)))``, so the draws of a run depend on (base_seed, r, j) only: any run can be
reproduced alone, and adding an entry at the end leaves the earlier entries' draws unchanged.
The scenario seed of run r is a 31-bit integer derived from SeedSequence([base_seed, r]).
"""

from __future__ import annotations

import dataclasses as dc
from typing import Any

import numpy as np

from dqdrake.algebra import quat_exp, quat_mul

OPERATIONS = ("add", "multiply", "rotate")
SUPPORT_SIGMAS = 3.0  # how far out a normal draw is checked before a campaign runs


class DispersionError(ValueError):
    """A dispersion entry or path that cannot apply; the message names the entry and field."""


@dc.dataclass(frozen=True)
class Failure:
    """With ``probability``, one of ``choices`` (element indices; none for a scalar field) is
    set to ``value``."""

    probability: float
    value: float = 0.0
    choices: tuple[int, ...] = ()


@dc.dataclass(frozen=True)
class Dispersion:
    """One entry of a campaign's ``dispersions`` list (see the module docstring)."""

    paths: tuple[str, ...]
    normal_sigma: Any = None
    uniform_half_width: Any = None
    failure: Failure | None = None
    operation: str = "add"

    def __post_init__(self) -> None:
        given = [
            name
            for name in ("normal_sigma", "uniform_half_width", "failure")
            if getattr(self, name) is not None
        ]
        where = f"dispersion {', '.join(self.paths)}"
        if len(given) != 1:
            raise DispersionError(
                f"{where}: give exactly one of normal_sigma, uniform_half_width, failure "
                f"(got {', '.join(given) or 'none'})"
            )
        if self.operation not in OPERATIONS:
            raise DispersionError(
                f"{where}: operation must be one of {', '.join(OPERATIONS)}, got {self.operation!r}"
            )
        for name in ("normal_sigma", "uniform_half_width"):
            value = getattr(self, name)
            if value is not None:
                a = np.asarray(value, dtype=float)
                if a.ndim > 1 or a.size == 0 or not np.all(np.isfinite(a)) or np.any(a < 0):
                    raise DispersionError(
                        f"{where}: {name} must be a non-negative number or a list of them, "
                        f"got {value!r}"
                    )
                object.__setattr__(self, name, float(a) if a.ndim == 0 else tuple(a.tolist()))
        f = self.failure
        if f is not None:
            if not 0.0 <= f.probability <= 1.0:
                raise DispersionError(
                    f"{where}: failure.probability must be in [0, 1], got {f.probability}"
                )
            if any(not isinstance(i, int) or i < 0 for i in f.choices):
                raise DispersionError(
                    f"{where}: failure.choices must be element indices (integers >= 0)"
                )

    @property
    def scale(self):
        return self.normal_sigma if self.normal_sigma is not None else self.uniform_half_width


def run_seed(base_seed: int, run: int) -> int:
    """The scenario seed of run ``run``: a deterministic 31-bit function of (base_seed, run)."""
    state = np.random.SeedSequence([base_seed, run]).generate_state(1, dtype=np.uint32)
    return int(state[0] & 0x7FFFFFFF)


def entry_rng(base_seed: int, run: int, entry: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([base_seed, run], spawn_key=(entry,)))


def get_path(obj, path: str):
    """The field at a dotted path of nested dataclasses, e.g. ``platform.thrust_factor``."""
    value = obj
    walked = []
    for name in path.split("."):
        if not dc.is_dataclass(value) or name not in {f.name for f in dc.fields(value)}:
            where = ".".join(walked) or "the scenario"
            if dc.is_dataclass(value):
                fields = ", ".join(f.name for f in dc.fields(value))
                raise DispersionError(
                    f"{path}: {where} ({type(value).__name__}) has no field {name!r}; "
                    f"its fields: {fields}"
                )
            raise DispersionError(f"{path}: {where} is a value, not a mapping of fields")
        value = getattr(value, name)
        walked.append(name)
    return value


def set_path(obj, path: str, value) -> None:
    *parents, name = path.split(".")
    owner = get_path(obj, ".".join(parents)) if parents else obj
    get_path(obj, path)  # the same checks and message for the last name
    setattr(owner, name, value)


def _numeric(value, path: str) -> np.ndarray:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.ndarray, list, tuple)):
        raise DispersionError(f"{path}: not a number or an array of numbers ({value!r})")
    a = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(a)):
        raise DispersionError(f"{path}: has non-finite entries")
    return a


def _draw_size(d: Dispersion, shape: tuple[int, ...]) -> tuple[int, ...]:
    """The shape of a normal or uniform entry's draw for a field of ``shape``."""
    try:
        return np.broadcast_shapes(np.shape(d.scale), shape)
    except ValueError:
        raise DispersionError(
            f"dispersion {', '.join(d.paths)}: {np.size(d.scale)} sigma/half-width values for a "
            f"field of shape {shape}"
        ) from None


def draw(d: Dispersion, rng: np.random.Generator, shape: tuple[int, ...]):
    """The entry's draw for a field of ``shape``: an array (normal, uniform), or
    ``(failed, index)`` for a failure. The generator is consumed the same way whatever the
    outcome, so a run's other draws never depend on it."""
    if d.failure is not None:
        u = rng.uniform()
        pick = rng.integers(len(d.failure.choices)) if d.failure.choices else 0
        index = d.failure.choices[pick] if d.failure.choices else None
        return bool(u < d.failure.probability), index
    size = _draw_size(d, shape)
    unit = rng.standard_normal(size) if d.normal_sigma is not None else rng.uniform(-1, 1, size)
    return unit * np.asarray(d.scale, dtype=float)


def _nominal(scenario, d: Dispersion) -> dict[str, np.ndarray]:
    return {p: _numeric(get_path(scenario, p), p) for p in d.paths}


def _draw_shape(d: Dispersion, nominal: dict[str, np.ndarray]) -> tuple[int, ...]:
    if d.failure is not None:
        return ()
    if d.operation == "rotate":
        return (3,)
    return max({a.shape for a in nominal.values()}, key=len)


def entry_values(d: Dispersion, nominal: dict[str, np.ndarray], drawn) -> dict[str, Any]:
    """The values the entry's fields take for one draw (of :func:`draw`'s form), from their
    nominal values ({path: array})."""
    values: dict[str, Any] = {}
    for path, a in nominal.items():
        if d.failure is not None:
            failed, index = drawn
            new = a.copy()
            if failed:
                if index is None and a.ndim:
                    raise DispersionError(
                        f"{path}: failure on an array field needs choices (element indices)"
                    )
                if index is not None and (a.ndim != 1 or index >= a.size):
                    raise DispersionError(
                        f"{path}: failure choice {index} is not an element of a field of "
                        f"shape {a.shape}"
                    )
                new[() if index is None else index] = d.failure.value
        elif d.operation == "rotate":
            new = _rotated(a, np.asarray(drawn, dtype=float), path)
        else:
            try:
                step = np.broadcast_to(drawn, a.shape) if a.ndim else drawn
            except ValueError:
                raise DispersionError(
                    f"{path}: a draw of shape {np.shape(drawn)} does not fit the field's "
                    f"shape {a.shape}"
                ) from None
            if a.ndim == 0 and np.ndim(step) != 0:
                raise DispersionError(
                    f"{path}: a scalar field, but the entry gives {np.size(step)} values"
                )
            new = a + step if d.operation == "add" else a * (1.0 + step)
        values[path] = new.tolist() if new.ndim else float(new)
    return values


def draw_dispersions(
    scenario, dispersions: list[Dispersion], base_seed: int, run: int
) -> dict[str, Any]:
    """The values every dispersed field takes in run ``run`` ({path: number or list}), from
    the scenario's current (nominal) values; the scenario is not changed."""
    values: dict[str, Any] = {}
    for j, d in enumerate(dispersions):
        nominal = _nominal(scenario, d)
        drawn = draw(d, entry_rng(base_seed, run, j), _draw_shape(d, nominal))
        for path, value in entry_values(d, nominal, drawn).items():
            if path in values:
                raise DispersionError(f"{path}: dispersed by more than one entry")
            values[path] = value
    return values


def support_values(scenario, d: Dispersion) -> list[tuple[str, dict[str, Any]]]:
    """The values the entry's draws reach at the edges of what it can draw, as (what was
    drawn, {path: value}) pairs: each failure choice (or the failure of a scalar field);
    every element at -w and at +w of a uniform draw; every element at -SUPPORT_SIGMAS and
    +SUPPORT_SIGMAS sigma of a normal draw (a draw outside has probability 0.27% per element).
    A campaign checks each against the scenario's validation before any run."""
    nominal = _nominal(scenario, d)
    if d.failure is not None:
        f = d.failure
        if f.choices:
            draws = [(f"failure.choices[{k}] = {c}", (True, c)) for k, c in enumerate(f.choices)]
        else:
            draws = [(f"failure.value {f.value:g}", (True, None))]
    else:
        size = _draw_size(d, _draw_shape(d, nominal))
        scale = np.broadcast_to(np.asarray(d.scale, dtype=float), size)
        if d.normal_sigma is not None:
            name, k, unit = "normal_sigma", SUPPORT_SIGMAS, " sigma"
        else:
            name, k, unit = "uniform_half_width", 1.0, " half-width"
        draws = [
            (f"{name}: every element drawn at {sign * k:+g}{unit}", sign * k * scale)
            for sign in (-1.0, 1.0)
        ]
    support = []
    for label, drawn in draws:
        try:
            support.append((label, entry_values(d, nominal, drawn)))
        except DispersionError as error:
            raise DispersionError(f"{label}: {error}") from None
    return support


def _rotated(q: np.ndarray, theta: np.ndarray, path: str) -> np.ndarray:
    """q ⊗ exp(θ/2) (Eq. 20's product; θ a rotation vector in the frame q rotates to)."""
    if q.shape != (4,):
        raise DispersionError(
            f"{path}: operation rotate applies to a quaternion [q0, q1, q2, q3], got shape "
            f"{q.shape}"
        )
    r = quat_mul(q / np.linalg.norm(q), quat_exp(theta / 2.0))
    return r / np.linalg.norm(r)


def apply_values(scenario, values: dict[str, Any]):
    """Sets each field to its drawn value (arrays stay numpy arrays, integers stay integers
    when the value is integral); returns the scenario."""
    for path, value in values.items():
        current = get_path(scenario, path)
        if isinstance(current, np.ndarray):
            new = np.array(value, dtype=float).reshape(current.shape)
        elif isinstance(current, int) and not isinstance(current, bool):
            if not float(value).is_integer():
                raise DispersionError(f"{path} is an integer field, got {value}")
            new = int(value)
        elif isinstance(current, (list, tuple)):
            new = type(current)(np.asarray(value, dtype=float).tolist())
        else:
            new = float(value)
        set_path(scenario, path, new)
    return scenario


def apply_override(scenario, path: str, value) -> None:
    """Sets one field to a fixed value from the campaign's ``overrides`` (before the
    dispersions), converted to the field's type; errors name ``overrides.<path>``."""
    current = get_path(scenario, path)
    where = f"overrides.{path}"
    if isinstance(current, bool):
        if not isinstance(value, bool):
            raise DispersionError(f"{where} must be true or false, got {value!r}")
        new = value
    elif isinstance(current, str) or current is None:
        new = value
    elif isinstance(current, (int, float, np.ndarray)):
        a = _numeric(value, where)
        if isinstance(current, np.ndarray):
            new = a
        elif a.ndim:
            raise DispersionError(f"{where} must be a number, got {value!r}")
        elif isinstance(current, int):
            if not float(a).is_integer():
                raise DispersionError(f"{where} must be an integer, got {value!r}")
            new = int(a)
        else:
            new = float(a)
    else:
        raise DispersionError(
            f"{where}: a {type(current).__name__} field cannot be overridden (give its leaves)"
        )
    set_path(scenario, path, new)
