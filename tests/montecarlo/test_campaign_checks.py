"""A campaign is refused at load, before any run, when a value it can draw, its overrides or
its duration make the scenario invalid (the error names the campaign field and the value); a
campaign file reads numbers as YAML 1.2 and refuses duplicate keys; a campaign with a failed
run says so in what the runner returns. No simulation runs here."""

import dataclasses as dc
import io
import json
from pathlib import Path

import pytest

from dqdrake.montecarlo import CampaignError, load_campaign
from dqdrake.montecarlo.dispersion import run_seed
from dqdrake.montecarlo.runner import run_campaign
from dqdrake.montecarlo.worker import dispersed_scenario, run_one

ROOT = Path(__file__).parents[2]
VSCMG = ROOT / "scenarios" / "platform_3dof_vscmg_imu_attitude_tracking.yaml"  # units 1-3 on


def _campaign(tmp_path: Path, body: str, runs: int = 3) -> Path:
    path = tmp_path / "c.yaml"
    path.write_text(f"scenario: {VSCMG}\nruns: {runs}\nbase_seed: 31\n{body}")
    return path


def _failure(choices: str, value: str = "0.0") -> str:
    return (
        "dispersions:\n  - path: platform.r_s_CR_S\n    uniform_half_width: [1.0e-5, 1.0e-5, 0.0]\n"
        "  - path: actuators.operational\n"
        f"    failure: {{probability: 0.3, choices: {choices}, value: {value}}}\n"
    )


def test_shipped_failure_campaign_loads(tmp_path):
    campaign = load_campaign(ROOT / "campaigns" / "platform_3dof_vscmg_failure.yaml")
    assert campaign.dispersions[0].failure.choices == (0, 1, 2)


def test_a_failure_choice_outside_the_field_is_refused_at_load(tmp_path):
    # four VSCMGs: element 7 does not exist; run 0 (base_seed 31) does not draw it
    path = _campaign(tmp_path, _failure("[0, 1, 7]"))
    with pytest.raises(
        CampaignError,
        match=r"c.yaml: dispersions\[1\] \(actuators.operational\): failure.choices\[2\] = 7: "
        r".*not an element of a field of shape \(4,\)",
    ):
        load_campaign(path)


def test_a_failure_choice_the_scenario_refuses_is_named_at_load(tmp_path):
    # in range, but the scenario's own validation refuses what it gives: unit 1 is the only
    # one on, so failing it leaves none; a value 2 is not a 0/1 flag
    only_one = "overrides:\n  actuators.operational: [0, 1, 0, 0]\n"
    with pytest.raises(
        CampaignError,
        match=r"dispersions\[1\] \(actuators.operational\), failure.choices\[1\] = 1: "
        r"actuators.operational must be four 0/1 flags, at least one 1",
    ):
        load_campaign(_campaign(tmp_path, only_one + _failure("[3, 1]")))
    with pytest.raises(CampaignError, match=r"failure.choices\[0\] = 0: .*0/1 flags"):
        load_campaign(_campaign(tmp_path, _failure("[0]", value="2.0")))


@pytest.mark.parametrize(
    "entry, drawn, message",
    [
        # a noise sigma scaled by (1 + U(-1.5, 1.5)) goes negative at the low end
        ("{path: sensors.imu.accel_sigma, uniform_half_width: 1.5, operation: multiply}",
         "uniform_half_width: every element drawn at -1 half-width", "sensors.imu.accel_sigma"),
        # K_i = 1e4 + N(0, 4000^2) is negative at -3 sigma (in 0.6% of the runs)
        ("{path: controller.K_i, normal_sigma: 4000.0}",
         "normal_sigma: every element drawn at -3 sigma", "controller.K_i must be positive"),
        # the upper end: a cutoff of 45 + 10 Hz is above half the 100 Hz IMU rate
        ("{path: sensors.imu.filter_cutoff_hz, uniform_half_width: 10.0}",
         "uniform_half_width: every element drawn at \\+1 half-width",
         "filter_cutoff_hz must be below half the IMU rate"),
    ],
)  # fmt: skip
def test_a_range_the_scenario_refuses_at_its_ends_is_named_at_load(tmp_path, entry, drawn, message):
    override = "overrides:\n  sensors.imu.filter_cutoff_hz: 45.0\n"
    path = _campaign(tmp_path, f"{override}dispersions:\n  - {entry}\n")
    with pytest.raises(CampaignError, match=rf"dispersions\[0\] .*, {drawn}: .*{message}"):
        load_campaign(path)


@pytest.mark.parametrize("value", [".inf", "-.inf", ".nan", "1.0e+308", "-1.0", "0"])
def test_a_non_finite_or_absurd_duration_is_refused_at_load(tmp_path, value):
    # 1e308 s is finite: the scenario's own check of the run's length refuses it, through
    # the campaign's duration applied as simulation.duration
    with pytest.raises(CampaignError, match=r"c.yaml: duration"):
        load_campaign(_campaign(tmp_path, f"duration: {value}\n"))


def _no_run(campaign, run):
    raise AssertionError(f"run {run} started")


def test_a_duration_given_after_loading_is_checked_before_the_output_folder(tmp_path, monkeypatch):
    """The command line's --duration replaces the loaded campaign's (dataclasses.replace):
    run_campaign checks it again before any run or file."""
    import dqdrake.montecarlo.runner as runner

    monkeypatch.setattr(runner, "run_one", _no_run)
    campaign = load_campaign(_campaign(tmp_path, "duration: 20.0\n"))
    out = tmp_path / "out"
    with pytest.raises(CampaignError, match=r"duration 1e\+308: "):
        run_campaign(dc.replace(campaign, duration=1e308), out, workers=1)
    assert not out.exists()


def test_a_campaign_bypassing_the_load_check_fails_its_runs_and_is_refused_by_the_runner(
    tmp_path, monkeypatch
):
    import dqdrake.montecarlo.runner as runner

    good = load_campaign(_campaign(tmp_path, _failure("[0, 1, 2]")))
    failure = dc.replace(good.dispersions[1].failure, probability=1.0, choices=(7,))
    entry = dc.replace(good.dispersions[1], failure=failure)
    bad = dc.replace(good, dispersions=(good.dispersions[0], entry))
    row = run_one(bad, 0)
    assert row["status"] == "failed" and "failure choice 7 is not an element" in row["reason"]
    monkeypatch.setattr(runner, "run_one", _no_run)
    with pytest.raises(CampaignError, match=r"failure.choices\[0\] = 7"):
        run_campaign(bad, tmp_path / "out", workers=1)
    assert not (tmp_path / "out").exists()


def test_campaign_numbers_are_read_as_yaml_1_2(tmp_path):
    body = (
        "duration: 2e1\n"
        "overrides:\n  controller.K_i: 1e4\n"
        "dispersions:\n"
        "  - path: platform.r_s_CR_S\n    uniform_half_width: [1e-5, 1e-5, 0e0]\n"
        "  - path: actuators.operational\n"
        "    failure: {probability: 3e-1, choices: [0, 1, 2], value: 0e0}\n"
    )
    campaign = load_campaign(_campaign(tmp_path, body))
    assert campaign.duration == 20.0
    assert dict(campaign.overrides) == {"controller.K_i": 1e4}
    assert campaign.dispersions[0].uniform_half_width == (1e-5, 1e-5, 0.0)
    assert campaign.dispersions[1].failure.probability == 0.3
    scenario, _ = dispersed_scenario(campaign, 0)
    assert scenario.controller.K_i == 1e4 and scenario.simulation.duration == 20.0


@pytest.mark.parametrize(
    "body, key, line",
    [
        ("runs: 4\n", "runs", 4),
        ("dispersions:\n  - path: platform.r_s_CR_S\n    normal_sigma: 1.0e-5\n"
         "    normal_sigma: 2.0e-5\n", "normal_sigma", 7),
    ],
)  # fmt: skip
def test_a_duplicate_key_in_a_campaign_file_is_refused(tmp_path, body, key, line):
    with pytest.raises(CampaignError, match=rf"c.yaml: duplicate key '{key}' at line {line}"):
        load_campaign(_campaign(tmp_path, body))


def test_dispersed_scenario_carries_the_campaign_duration(tmp_path):
    """A run's scenario alone gives that run (what --reproduce writes out): the campaign's
    duration is its simulation.duration, the draws and the seed are the row's."""
    campaign = load_campaign(_campaign(tmp_path, "duration: 2.5\n" + _failure("[0, 1, 2]")))
    scenario, values = dispersed_scenario(campaign, 2)
    assert scenario.simulation.duration == 2.5
    assert scenario.seed == run_seed(31, 2)
    assert list(scenario.platform.r_s_CR_S) == values["platform.r_s_CR_S"]


def _fake_rows(statuses):
    def run_one(campaign, run):
        status = statuses[run]
        return {"run": run, "seed": run, "status": status,
                "reason": None if status == "completed" else f"{status} because {run}",
                "sim_time_s": 1.0, "wall_time_s": 0.01, "dispersion": {},
                "metrics": {"m_deg": float(run)}}  # fmt: skip

    return run_one


@pytest.mark.parametrize(
    "statuses, status, failed",
    [
        (["completed", "stopped", "completed"], "completed", []),  # a stop is an outcome
        (["completed", "failed", "stopped"], "failed", [1]),
    ],
)
def test_runner_returns_the_campaign_status_and_the_failed_runs(
    tmp_path, monkeypatch, statuses, status, failed
):
    import dqdrake.montecarlo.runner as runner

    monkeypatch.setattr(runner, "run_one", _fake_rows(statuses))
    campaign = load_campaign(_campaign(tmp_path, ""))
    log = io.StringIO()
    summary = run_campaign(campaign, tmp_path / "out", workers=1, stream=log)
    assert summary["status"] == status and summary["failed_runs"] == failed
    assert summary["complete"]
    assert json.loads((tmp_path / "out" / "summary.json").read_text()) == summary
    if failed:
        assert "montecarlo: 1 of 3 runs failed (run 1: failed because 1)" in log.getvalue()
    else:
        assert "failed" not in log.getvalue()


def test_the_nominal_scenario_is_parsed_once_and_each_run_gets_its_own_copy(tmp_path):
    import numpy as np

    from dqdrake.montecarlo.campaign import nominal_scenario

    campaign = load_campaign(_campaign(tmp_path, "duration: 1.0\n"))
    first = nominal_scenario(campaign)
    nominal = first.initial_state.euler_deg.copy()
    first.initial_state.euler_deg += 10.0  # a run's dispersion applied in place
    second = nominal_scenario(campaign)
    np.testing.assert_array_equal(second.initial_state.euler_deg, nominal)
    assert second.simulation.duration == 1.0
    # Another campaign (another duration) is not served the first one's scenario.
    other = load_campaign(_campaign(tmp_path, "duration: 2.0\n"))
    assert nominal_scenario(other).simulation.duration == 2.0
