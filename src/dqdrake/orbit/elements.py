"""Classical orbital elements to ECI position and velocity (two-body), for seed Table 2."""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np

from dqdrake.dynamics.environment import MU_EARTH, R_EARTH


@dc.dataclass(frozen=True)
class OrbitalElements:
    """Osculating elements; angles in radians (Table 2 gives perigee altitude, not a)."""

    semi_major_axis: float
    eccentricity: float
    inclination: float
    raan: float
    argument_of_perigee: float
    true_anomaly: float

    @classmethod
    def from_perigee_altitude(
        cls,
        perigee_altitude: float,
        eccentricity: float,
        inclination_deg: float,
        raan_deg: float,
        argument_of_perigee_deg: float,
        true_anomaly_deg: float,
    ) -> OrbitalElements:
        """Elements from Table 2's form: perigee altitude [m] above R_EARTH, angles in degrees."""
        if not 0.0 <= eccentricity < 1.0:
            raise ValueError(
                f"eccentricity must be in [0, 1) for a closed orbit, got {eccentricity}"
            )
        if perigee_altitude <= 0.0:
            raise ValueError(f"perigee_altitude must be positive, got {perigee_altitude} m")
        r_perigee = R_EARTH + perigee_altitude
        return cls(
            semi_major_axis=r_perigee / (1.0 - eccentricity),
            eccentricity=eccentricity,
            inclination=math.radians(inclination_deg),
            raan=math.radians(raan_deg),
            argument_of_perigee=math.radians(argument_of_perigee_deg),
            true_anomaly=math.radians(true_anomaly_deg),
        )

    def mean_motion(self, mu: float = MU_EARTH) -> float:
        """n = sqrt(mu / a^3) (§3.3.2, no J2)."""
        return math.sqrt(mu / self.semi_major_axis**3)

    def period(self, mu: float = MU_EARTH) -> float:
        return 2.0 * math.pi / self.mean_motion(mu)

    def to_state(self, mu: float = MU_EARTH) -> tuple[np.ndarray, np.ndarray]:
        """(r^I, v^I) in ECI: perifocal state rotated by R3(-RAAN) R1(-i) R3(-omega)."""
        a, e, nu = self.semi_major_axis, self.eccentricity, self.true_anomaly
        p = a * (1.0 - e * e)
        r = p / (1.0 + e * math.cos(nu))
        r_pqw = np.array([r * math.cos(nu), r * math.sin(nu), 0.0])
        v_pqw = math.sqrt(mu / p) * np.array([-math.sin(nu), e + math.cos(nu), 0.0])
        R = _rot_z(self.raan) @ _rot_x(self.inclination) @ _rot_z(self.argument_of_perigee)
        return R @ r_pqw, R @ v_pqw


def _rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rot_x(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


MOLNIYA = OrbitalElements.from_perigee_altitude(813.2e3, 0.7, 63.4, 329.6, 270.0, 180.0)
GEO = OrbitalElements.from_perigee_altitude(35786e3, 0.0, 0.0, 0.0, 0.0, 0.0)
ORBITS = {"molniya": MOLNIYA, "geo": GEO}  # Table 2, by the name a scenario gives
