"""Unit conversions, defined once: a scenario field ending in ``_deg`` or ``_rpm`` is
converted with these (code works in SI: radians, rad/s)."""

import math

DEG = math.pi / 180.0  # [rad] per degree
RPM = 2.0 * math.pi / 60.0  # [rad/s] per revolution per minute
