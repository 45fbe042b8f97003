"""Scenario files: the shipped ones load; bad input gives one clear error naming the field.
Files are read as Drake reads them (YAML 1.2 numbers), with no duplicate keys, no non-finite
numbers, names that are file names, and runs that can finish."""

import re
from pathlib import Path

import numpy as np
import pytest

from dqdrake.config import ConfigError
from dqdrake.scenario import load_scenario, parse_scenario
from dqdrake.scenario.yaml_text import Tagged, load_yaml

SCENARIOS = sorted((Path(__file__).parents[2] / "scenarios").glob("*.yaml"))
BASE_PATH = Path(__file__).parents[2] / "scenarios" / "rigid_body_sinusoidal_tracking.yaml"
BASE = BASE_PATH.read_text()
PLATFORM = (
    Path(__file__).parents[2] / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml"
).read_text()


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
    with pytest.raises(ConfigError) as info:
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
    with pytest.raises(ConfigError, match="no scenario file"):
        load_scenario("does/not/exist.yaml")


def test_wrong_scalar_type_names_the_field():
    assert "body.mass must be a number" in _error(BASE.replace("mass: 1.0", "mass: heavy"))
    assert "seed must be an integer" in _error(BASE.replace("seed: 1", "seed: 1.5"))


@pytest.mark.parametrize(
    ("text", "value"),
    [("1e-8", 1e-8), ("1e3", 1000.0), ("-2E-4", -2e-4), ("1.0e308", 1e308), (".5", 0.5)],
)
def test_exponent_numbers_are_floats_as_in_yaml_1_2(text, value):
    assert load_yaml(f"x: {text}") == {"x": value}


def test_yaml_1_1_booleans_are_strings_and_integers_stay_integers():
    assert load_yaml("a: on\nb: no\nc: true\nd: 12\ne: 0x1F") == {
        "a": "on",
        "b": "no",
        "c": True,
        "d": 12,
        "e": 31,
    }


def test_tags_are_kept():
    value = load_yaml("c: !VelocityFree {kp: 1e-1}")["c"]
    assert isinstance(value, Tagged) and value.tag == "VelocityFree" and value["kp"] == 0.1


def test_scenario_accepts_exponent_numbers():
    s = parse_scenario(BASE.replace("  kp: 0.2", "  kp: 2e-1"))
    assert s.controller.kp == 0.2


def test_duplicate_key_names_the_key_and_both_lines():
    message = _error(BASE.replace("  kp: 0.2", "  kp: 0.2\n  kp: 0.3"))
    assert "duplicate key 'kp'" in message and "first at line 27" in message


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf"])
def test_non_finite_number_names_the_field(value):
    assert "controller.kp must be a finite number" in _error(
        BASE.replace("  kp: 0.2", f"  kp: {value}")
    )


@pytest.mark.parametrize("name", ["..", "../escape", "/tmp/abs", ".hidden", "a b", ""])
def test_name_must_be_a_file_name(name):
    message = _error(BASE.replace("name: rigid_body_sinusoidal_tracking", f"name: '{name}'"))
    assert "name must be a file name" in message


def test_duration_that_could_never_finish_is_refused():
    message = _error(BASE.replace("  duration: 300.0", "  duration: 1.0e+308"))
    assert "could not finish" in message or "logged samples" in message


def test_plant_step_too_small_for_the_duration_names_the_step():
    message = _error(PLATFORM.replace("plant_time_step: 0.002", "plant_time_step: 1.0e-8"))
    assert "plant_time_step" in message and "could not finish" in message


def test_rate_too_high_names_the_rate():
    message = _error(BASE + "control_rate_hz: 1.0e+12\n")
    assert "control_rate_hz = 1e+12" in message and "could not finish" in message


def test_frequency_in_an_array_too_high_names_its_element():
    bench = (Path(__file__).parents[2] / "scenarios" / "filter_bench_case2_imu.yaml").read_text()
    text = re.sub(r"omega_frequency_hz: \[([^,\]]+)", "omega_frequency_hz: [1.0e+300", bench)
    assert text != bench
    assert "truth.omega_frequency_hz[0] = 1e+300" in _error(text)


def test_absurd_platform_rate_is_refused_before_drake_aborts_on_it():
    # 1e300 deg/s makes the plant's joint angle infinite in a step: Drake aborts the process.
    text = PLATFORM.replace("omega_deg_s: [0.3462,", "omega_deg_s: [1.0e+300,")
    assert "initial_state.omega_deg_s must be within" in _error(text)
