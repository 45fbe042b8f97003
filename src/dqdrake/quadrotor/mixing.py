"""The thrust mixing of Eq. (16): rotor thrusts [T_1..T_4] -> [T, M_x, M_y, M_z].

With the linearised drag delta_j = c T_j (Eq. 8), Eqs. (14)-(15) are linear in the thrusts:

    [T  ]   [ 1   1   1   1 ] [T_1]
    [M_x] = [ 0  -l   0   l ] [T_2]
    [M_y]   [ l   0  -l   0 ] [T_3]
    [M_z]   [ c  -c   c  -c ] [T_4]

Its determinant is -8 c l^2 (non-zero for l, c > 0), so the thrusts are unique for every
wrench; the inverse is closed form.
"""

from __future__ import annotations

import numpy as np


def mixing_matrix(l: float, c: float) -> np.ndarray:
    """The 4x4 matrix of Eq. (16): [T, M_x, M_y, M_z] = mixing_matrix(l, c) @ [T_1..T_4]."""
    return np.array(
        [
            [1.0, 1.0, 1.0, 1.0],
            [0.0, -l, 0.0, l],
            [l, 0.0, -l, 0.0],
            [c, -c, c, -c],
        ]
    )


def inverse_mixing_matrix(l: float, c: float) -> np.ndarray:
    """The inverse of Eq. (16) in closed form: T_j from [T, M_x, M_y, M_z]."""
    a, b, d = 0.25, 0.5 / l, 0.25 / c
    return np.array(
        [
            [a, 0.0, b, d],
            [a, -b, 0.0, -d],
            [a, 0.0, -b, d],
            [a, b, 0.0, -d],
        ]
    )
