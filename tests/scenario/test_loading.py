"""Scenario files: the shipped ones load; bad input gives one clear error naming the field."""

import re
from pathlib import Path

import numpy as np
import pytest

from dqdrake.scenario import ScenarioError, load_scenario, parse_scenario

SCENARIOS = sorted((Path(__file__).parents[2] / "scenarios").glob("*.yaml"))
BASE_PATH = Path(__file__).parents[2] / "scenarios" / "rigid_body_sinusoidal_tracking.yaml"
BASE = BASE_PATH.read_text()


def test_scenarios_are_shipped():
    assert len(SCENARIOS) >= 3


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_shipped_scenario_loads_and_is_named_after_its_file(path):
    scenario = load_scenario(path)
    assert scenario.name == path.stem


def test_seed_data_of_section_3_3_1():
    s = load_scenario(BASE_PATH)
    np.testing.assert_allclose(s.body.inertia, np.diag([1.0, 0.63, 0.85]))
    np.testing.assert_allclose(s.initial_state.r_BD_B, [20, 20, 10])
    # The seed prints q_BD(0) to 4 decimals (norm 1.0000365); it is normalised on load.
    np.testing.assert_allclose(np.linalg.norm(s.initial_state.q_BD), 1.0, atol=1e-15)
    np.testing.assert_allclose(s.initial_state.q_BD, [0.3320, 0.4618, 0.1917, 0.7999], atol=1e-4)


def test_velocity_free_controller_is_a_tagged_union():
    s = parse_scenario(BASE.replace("!VelocityFeedback", "!VelocityFree"))
    assert type(s.controller).__name__ == "VelocityFree"


def _error(text: str) -> str:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, source="test.yaml")
    message = str(info.value)
    assert message.startswith("test.yaml: ")
    return message


def test_unknown_key_names_its_path_and_the_expected_keys():
    message = _error(BASE.replace("  kd: 0.4", "  kd: 0.4\n  ki: 1.0"))
    assert "controller.ki" in message and "kp" in message


def test_unknown_top_level_key():
    assert "'colour'" in _error(BASE + "colour: red\n")


def test_wrong_size_array_names_the_field():
    message = _error(BASE.replace("r_BD_B: [20.0, 20.0, 10.0]", "r_BD_B: [20.0, 20.0]"))
    assert "initial_state.r_BD_B" in message and "3" in message


def test_non_unit_quaternion_names_the_field():
    message = _error(BASE.replace("q_BD: [0.3320, 0.4618, 0.1917, 0.7999]", "q_BD: [1, 1, 0, 0]"))
    assert "initial_state.q_BD" in message and "unit" in message


def test_non_positive_definite_inertia_names_the_field():
    text = BASE.replace("[0.0, 0.63, 0.0]", "[0.0, -0.63, 0.0]")
    message = _error(text)
    assert "body.inertia" in message and "positive definite" in message


def test_non_physical_inertia_names_the_field():
    message = _error(BASE.replace("[0.0, 0.0, 0.85]", "[0.0, 0.0, 5.0]"))
    assert "body.inertia" in message and "triangle" in message


def test_wrong_controller_tag():
    message = _error(BASE.replace("!VelocityFeedback", "!Bangbang"))
    assert "controller" in message and "!VelocityFree" in message


def test_negative_duration_and_unknown_integrator():
    assert "simulation.duration" in _error(re.sub(r"duration: [\d.]+", "duration: -1", BASE))
    assert "simulation.integrator" in _error(
        re.sub(r"integrator: \w+", "integrator: magic", BASE, count=1)
    )


def test_missing_section():
    text = BASE[: BASE.index("controller:")] + BASE[BASE.index("simulation:") :]
    assert "controller" in _error(text)


def test_missing_file():
    with pytest.raises(ScenarioError, match="no scenario file"):
        load_scenario("does/not/exist.yaml")


def test_wrong_scalar_type_names_the_field():
    assert "body.mass must be a number" in _error(BASE.replace("mass: 1.0", "mass: heavy"))
    assert "seed must be an integer" in _error(BASE.replace("seed: 1", "seed: 1.5"))
