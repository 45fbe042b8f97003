"""The orbit kind's schema is a composition: validating a scenario runs every section's own
check under the section's name (a branch's under ``branches[i].``), so a bad field anywhere is
named by its dotted path."""

import copy
import re
from pathlib import Path

import numpy as np
import pytest

from dqdrake.config import ConfigError
from dqdrake.orbit.scenario import validate
from dqdrake.scenario import load_scenario

SCENARIOS = Path(__file__).parents[2] / "scenarios"
RIGID_BODY = load_scenario(SCENARIOS / "rigid_body_sinusoidal_tracking.yaml")
MOLNIYA = load_scenario(SCENARIOS / "orbit_molniya_ellipse_tracking.yaml")
BRANCHES = load_scenario(SCENARIOS / "orbit_velocity_free_vs_dq_mekf.yaml")
INERTIA_FREE = load_scenario(SCENARIOS / "orbit_geo_mass_inertia_identification.yaml")


@pytest.mark.parametrize(
    ("scenario", "change", "message"),
    [
        (RIGID_BODY, lambda s: setattr(s.body, "mass", 0.0), "body.mass must be positive"),
        (
            RIGID_BODY,
            lambda s: setattr(s.initial_state, "r_BD_B", [1.0]),
            "initial_state.r_BD_B must be a list of 3",
        ),
        (
            RIGID_BODY,
            lambda s: setattr(s.reference, "q_DI_0", [2.0, 0.0, 0.0, 0.0]),
            "reference.q_DI_0 must be a unit",
        ),
        (RIGID_BODY, lambda s: setattr(s.controller, "kd", 0.0), "controller.kd must be positive"),
        (
            MOLNIYA,
            lambda s: setattr(s.environment, "f_d", np.zeros(5)),
            "environment.f_d must be a list of 6",
        ),
        (MOLNIYA, lambda s: setattr(s.reference, "orbit", "leo"), "reference.orbit must be one"),
        (
            MOLNIYA,
            lambda s: setattr(s.reference.relative_motion, "a_e", 0.0),
            "reference.relative_motion.a_e must be positive",
        ),
        (
            BRANCHES,
            lambda s: setattr(s.pose_sensor, "rate_hz", 0.0),
            "pose_sensor.rate_hz must be positive",
        ),
        (
            BRANCHES,
            lambda s: setattr(s.branches[0].controller, "kf", 0.0),
            "branches[0].controller.kf must be positive",
        ),
        (
            BRANCHES,
            lambda s: setattr(s.branches[1].estimator, "R", np.ones(7)),
            "branches[1].estimator.R must be a list of 8",
        ),
        (
            INERTIA_FREE,
            lambda s: setattr(s.controller, "K_i", np.ones(5)),
            "controller.K_i must be a number times the identity, 7 diagonal entries",
        ),
    ],
)
def test_every_section_is_checked_under_its_name(scenario, change, message):
    scenario = copy.deepcopy(scenario)
    change(scenario)
    with pytest.raises(ConfigError, match="^" + re.escape(message)):
        validate(scenario)
