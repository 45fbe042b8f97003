"""The accelerometer model shared by the IMU sensors and the filters that use them (§4.5)."""

import dataclasses as dc

import numpy as np


@dc.dataclass(frozen=True)
class ImuModel:
    """The accelerometer's scaling constant c [m/s^2 per unit of n], its location r^B_A/B [m]
    and the gravitational acceleration g_I [m/s^2] (§4.6: c = 9.8, r = [0.113, -0.016,
    -0.089])."""

    c: float = 9.8
    r_AB_B: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    g_I: np.ndarray = dc.field(default_factory=lambda: np.array([0.0, 0.0, 9.81]))

    def __post_init__(self) -> None:
        if not (np.isfinite(self.c) and self.c > 0.0):
            raise ValueError(f"c must be positive, got {self.c}")
        for name in ("r_AB_B", "g_I"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (3,):
                raise ValueError(f"{name} must have 3 entries, got shape {value.shape}")
            object.__setattr__(self, name, value)
