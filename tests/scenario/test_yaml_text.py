"""Scenario files are read as Drake reads them (YAML 1.2 numbers), with no duplicate keys, no
non-finite numbers, names that are file names, and runs that can finish."""

import re
from pathlib import Path

import pytest

from dqdrake.scenario import ScenarioError, parse_scenario
from dqdrake.scenario.yaml_text import Tagged, load_yaml

BASE = (Path(__file__).parents[2] / "scenarios" / "rigid_body_sinusoidal_tracking.yaml").read_text()
PLATFORM = (
    Path(__file__).parents[2] / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml"
).read_text()


def _error(text: str) -> str:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, source="test.yaml")
    assert str(info.value).startswith("test.yaml: ")
    return str(info.value)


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
    assert "duplicate key 'kp'" in message and "first at line 26" in message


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
