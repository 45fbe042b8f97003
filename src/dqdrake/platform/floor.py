"""The floor under the platform (seed §6.1.7.1): its slope, constant or the gradient of
a height map, and the in-plane force of gravity it gives the levitating platform (Eq. 209),
as a plain function and as :class:`FloorSlope` for the plant's applied-force port. (No
``from __future__ import annotations`` here: ``yaml_load_typed`` reads FloorConfig's real
types.)"""

import bisect
import dataclasses as dc

import numpy as np
from pydrake.systems.framework import (
    BasicVector,
    Context,
)

from dqdrake.algebra.any_scalar import clip_float
from dqdrake.config import ConfigError, vector
from dqdrake.platform.multibody import PlatformModel
from dqdrake.systems.lean_leaf_system import LeanLeafSystem


@dc.dataclass
class FloorConfig:
    """The floor's slope (f_x, f_y) = dz/dx, dz/dy [rad] of the floor z = f(x, y) (K_I down):
    constant ``slope`` unless a height map is given (§6.1.7.1).

    The map is a height field: heights ``map_z`` [m] (K_I down) at the nodes of the grid
    ``map_x``, ``map_y`` [m] (each strictly increasing, at least 2 nodes), of shape
    (len(map_y), len(map_x)) (row j at map_y[j], column i at map_x[i]), interpolated
    bilinearly within each cell. The slope is the exact gradient of that interpolant, so the
    in-plane gravity force does no work around a closed path inside the grid (up to the seed's
    tangent normalisation 1/n_x, 1/n_y of :class:`FloorSlope`, a relative O(f^2) effect).
    Within a cell f_x varies along y only and f_y along x only, at the cell's twist
    d f_x/dy = d f_y/dx = (z_11 - z_10 - z_01 + z_00) / (dx dy). Outside the grid the slope
    is held at its value at the grid's nearest point (a gradient there only where the edge
    cells have no twist): keep the path inside the grid."""

    slope: np.ndarray = dc.field(default_factory=lambda: np.zeros(2))
    map_x: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    map_y: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    map_z: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))

    @property
    def has_map(self) -> bool:
        return any(np.size(a) for a in (self.map_x, self.map_y, self.map_z))

    def check(self, path: str = "floor") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless the slope is two finite numbers
        or the map a grid of finite heights (not both); arrays become numpy."""
        self.slope = vector(self.slope, 2, f"{path}.slope")
        if not self.has_map:
            return
        if np.any(self.slope != 0.0):
            raise ConfigError(
                f"{path}: give a constant slope or a height map (map_x, map_y, map_z), not both"
            )
        xs, ys = (np.array(a, dtype=float).reshape(-1) for a in (self.map_x, self.map_y))
        for name, grid in (("map_x", xs), ("map_y", ys)):
            if len(grid) < 2:
                raise ConfigError(f"{path}.{name} must have at least 2 nodes, got {grid.tolist()}")
            if not np.all(np.isfinite(grid)) or not np.all(np.diff(grid) > 0.0):
                raise ConfigError(
                    f"{path}.{name} must be finite and strictly increasing, got {grid.tolist()}"
                )
        z = np.array(self.map_z, dtype=float)
        if z.shape != (len(ys), len(xs)):
            raise ConfigError(
                f"{path}.map_z must have shape (len(map_y), len(map_x)) = "
                f"{(len(ys), len(xs))}, got {z.shape}"
            )
        if not np.all(np.isfinite(z)):
            raise ConfigError(f"{path}.map_z must be finite")
        self.map_x, self.map_y, self.map_z = xs, ys, z


def floor_map(floor: FloorConfig) -> tuple[list, list, list] | None:
    """``floor``'s height map as (map_x, map_y, map_z) lists of floats (map_z a list of rows),
    or None without one."""
    if not floor.has_map:
        return None
    xs, ys = (np.asarray(a, dtype=float).reshape(-1).tolist() for a in (floor.map_x, floor.map_y))
    return xs, ys, np.asarray(floor.map_z, dtype=float).tolist()


def _cell(nodes: list, v: float) -> int:
    """The cell of ``v`` among the increasing ``nodes``: numpy's clip(searchsorted(nodes, v) -
    1, 0, len - 2), NaN sorting last as numpy sorts it."""
    k = len(nodes) if v != v else bisect.bisect_left(nodes, v)
    return min(max(k - 1, 0), len(nodes) - 2)


def _height_gradient(grid, x: float, y: float) -> np.ndarray:
    """(f_x, f_y): the gradient of the bilinear interpolant of the heights on ``grid`` = (map_x,
    map_y, map_z) (:func:`floor_map`) at (x, y), in the cell holding it; outside the grid, at
    the nearest point of the edge cells. On Python floats (a plant evaluates it at every step),
    the values numpy's searchsorted and clip give."""
    xs, ys, z = grid
    i, j = _cell(xs, x), _cell(ys, y)
    dx, dy = xs[i + 1] - xs[i], ys[j + 1] - ys[j]
    a = clip_float((x - xs[i]) / dx, 0.0, 1.0)
    b = clip_float((y - ys[j]) / dy, 0.0, 1.0)
    # z = (1-a)(1-b) z00 + a(1-b) z01 + (1-a) b z10 + a b z11: z00 = z[j][i], z01 = z[j][i + 1]
    # (the next node along x), z10 = z[j + 1][i] (along y), z11 = z[j + 1][i + 1].
    z00, z01, z10, z11 = z[j][i], z[j][i + 1], z[j + 1][i], z[j + 1][i + 1]
    return np.array(
        [
            ((1.0 - b) * (z01 - z00) + b * (z11 - z10)) / dx,
            ((1.0 - a) * (z10 - z00) + a * (z11 - z01)) / dy,
        ]
    )


def _slope_on(grid, slope: np.ndarray, x: float, y: float) -> np.ndarray:
    """(f_x, f_y) at (x, y): the constant ``slope`` without a height map (``grid`` None),
    else the gradient of the map's interpolant."""
    return slope if grid is None else _height_gradient(grid, x, y)


def _downhill_force(mg: float, slope: np.ndarray) -> np.ndarray:
    """Gravity's components m g f_x / n_x, m g f_y / n_y along the floor's tangents [1, 0,
    f_x] / n_x and [0, 1, f_y] / n_y (Eq. 209) [N]."""
    return mg * slope / np.hypot(1.0, slope)


def floor_slope(floor: FloorConfig, x: float, y: float) -> np.ndarray:
    """The slope (f_x, f_y) of ``floor`` at CR's (x, y) (see :class:`FloorConfig`)."""
    return _slope_on(floor_map(floor), np.asarray(floor.slope, float), x, y)


def floor_force_I(floor: FloorConfig, m_t: float, g: float, x: float, y: float) -> np.ndarray:
    """The in-plane gravity force on the platform [N] in I at CR's (x, y), as
    :class:`FloorSlope` applies it, and 0 along K_I."""
    return np.array([*_downhill_force(m_t * g, floor_slope(floor, x, y)), 0.0])


class FloorSlope(LeanLeafSystem):
    """The gravity component along a sloped floor (§6.1.7.1), as generalized forces on the
    floor joint's x and y.

    .. pydrake_system::

        name: FloorSlope
        input_ports:
        - state
        output_ports:
        - generalized_force

    The floor is z = f(x, y) (K_I down); at CR's (x, y) the tangents are [1, 0, f_x]/n_x and
    [0, 1, f_y]/n_y (Eq. 209), and gravity's component along them, m_t g f_x / n_x and
    m_t g f_y / n_y, pushes the platform downhill (``floor``: a :class:`FloorConfig`). The
    slope is constant, or the gradient of a bilinearly interpolated height map ``map_z`` on the
    grid ``map_x``, ``map_y`` (piecewise per cell, held at the edge cells' values outside it),
    so that the floor is a surface and its in-plane force derives from the height.
    """

    def __init__(self, model: PlatformModel, floor: FloorConfig | None = None) -> None:
        super().__init__()
        if not model.has_floor:
            raise ValueError(f"the {model.configuration} platform has no floor joint")
        floor = floor or FloorConfig()
        p, plant = model.parameters, model.plant
        self._mg = p.m_t * p.g
        self._slope = np.array(floor.slope, dtype=float)
        if self._slope.shape != (2,):
            raise ValueError(f"floor.slope must be (f_x, f_y), got {self._slope.tolist()}")
        self._map = floor_map(floor)
        floor = plant.GetJointByName("floor")
        self._iq, self._iv = floor.position_start(), floor.velocity_start()
        self._nv = plant.num_velocities()
        self._x = self.DeclareVectorInputPort("state", plant.num_positions() + self._nv)
        # A constant slope does not depend on where the platform is: computed once.
        depends = {self._x.ticket()} if self._map is not None else {self.nothing_ticket()}
        self.DeclareVectorOutputPort(
            "generalized_force", self._nv, self._calc, prerequisites_of_calc=depends
        )

    def slope_at(self, x: float, y: float) -> np.ndarray:
        return _slope_on(self._map, self._slope, x, y)

    def constant_generalized_force(self) -> np.ndarray | None:
        """The generalized forces of a constant slope (they do not depend on where the platform
        is), or None for a height map."""
        return None if self._map is not None else self._generalized_force(self._slope)

    def _generalized_force(self, slope: np.ndarray) -> np.ndarray:
        """The generalized forces of gravity along a floor of ``slope`` (f_x, f_y)."""
        tau = np.zeros(self._nv)
        tau[self._iv : self._iv + 2] = _downhill_force(self._mg, slope)
        return tau

    def _calc(self, context: Context, output: BasicVector) -> None:
        if self._map is None:
            slope = self._slope
        else:
            x, y = self._x.Eval(context)[self._iq : self._iq + 2].tolist()
            slope = self.slope_at(x, y)
        output.SetFromVector(self._generalized_force(slope))
