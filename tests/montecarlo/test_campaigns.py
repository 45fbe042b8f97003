"""Campaigns through Drake: one short campaign (10 runs of the first 1 s of §6.7.4, dispersed)
run serially, on the local pool, on a Dask LocalCluster by its scheduler address, killed and
resumed; every way gives the serial per-run metrics exactly, and each run can be reproduced
alone. The NEES probe gives simulate()'s results plus the pose covariance. (The pool's speed-up
is measured in benchmarks/, never asserted.)"""

import dataclasses as dc
import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from dqdrake.montecarlo import load_campaign
from dqdrake.montecarlo.runner import run_campaign
from dqdrake.montecarlo.worker import dispersed_scenario, run_one
from dqdrake.scenario import simulate

ROOT = Path(__file__).parents[2]
SCENARIO = ROOT / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml"
RUNS = 10

CAMPAIGN = f"""
name: short_5dof
scenario: {SCENARIO}
runs: {RUNS}
base_seed: 77
duration: 1.0
dispersions:
  - path: initial_state.euler_deg
    normal_sigma: [0.5, 0.5, 0.5]
  - path: estimator.r_CR_OI_I_0
    normal_sigma: [0.003, 0.003, 0.0]
  - path: platform.r_s_CR_S
    uniform_half_width: [1.0e-4, 1.0e-4, 1.0e-4]
  - path: platform.thrust_factor
    normal_sigma: 0.02
  - paths: [sensors.vicon.sigma_q, sensors.vicon.sigma_r, sensors.rate_gyros.sigma_deg_s]
    uniform_half_width: 0.25
    operation: multiply
"""


def _metrics(out: Path) -> dict[int, tuple]:
    rows = [json.loads(x) for x in (out / "runs.jsonl").read_text().splitlines()]
    return {r["run"]: (r["seed"], r["status"], r["dispersion"], r["metrics"]) for r in rows}


@pytest.fixture(scope="module")
def campaign_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("campaign") / "short_5dof.yaml"
    path.write_text(CAMPAIGN)
    return path


@pytest.fixture(scope="module")
def serial(campaign_file, tmp_path_factory):
    """The uninterrupted reference: every run in this process, one after the other."""
    out = tmp_path_factory.mktemp("serial")
    summary = run_campaign(load_campaign(campaign_file), out, workers=1)
    return out, summary


def test_serial_campaign_writes_every_report(serial):
    out, summary = serial
    assert summary["complete"] and summary["finished_runs"] == RUNS
    assert summary["statuses"] == {"completed": RUNS}
    for name in ("runs.jsonl", "runs.csv", "percentiles.json", "summary.json", "campaign.json"):
        assert (out / name).is_file(), name
    table = json.loads((out / "percentiles.json").read_text())
    p = table["final_position_error_cm"]
    assert p["n"] == RUNS and p["p5"] <= p["p50"] <= p["p95"]
    assert (out / "histograms" / "final_position_error_cm.png").is_file()
    assert len((out / "runs.csv").read_text().splitlines()) == RUNS + 1
    # the draws differ between runs, and so do the results
    metrics = _metrics(out)
    assert len({m[0] for m in metrics.values()}) == RUNS
    assert len({m[3]["final_position_error_cm"] for m in metrics.values()}) == RUNS


def test_a_run_is_reproduced_alone(serial, campaign_file):
    out, _ = serial
    campaign = load_campaign(campaign_file)
    row = run_one(campaign, 7)
    assert (row["seed"], row["status"], row["dispersion"], row["metrics"]) == _metrics(out)[7]
    scenario, values = dispersed_scenario(campaign, 7)
    assert scenario.seed == row["seed"] and values == row["dispersion"]
    assert list(scenario.initial_state.euler_deg) == values["initial_state.euler_deg"]
    # the scenario alone is the run (the campaign's duration included): what --reproduce runs
    assert scenario.simulation.duration == campaign.duration == 1.0
    assert simulate(scenario).metrics == row["metrics"]


def test_local_pool_gives_the_serial_rows(serial, campaign_file, tmp_path):
    """Two worker processes give every run's row as the serial campaign does (the speed-up
    is measured in benchmarks/speed/montecarlo_pool_speedup.py, not asserted here)."""
    out, _ = serial
    summary = run_campaign(load_campaign(campaign_file), tmp_path, workers=2)
    assert summary["complete"] and summary["executed_on"] == "2 local process(es)"
    assert summary["status"] == "completed" and summary["failed_runs"] == []
    assert _metrics(tmp_path) == _metrics(out)


def test_dask_cluster_by_address_gives_the_serial_metrics(serial, campaign_file, tmp_path):
    distributed = pytest.importorskip(
        "distributed", reason="dask.distributed is not installed (pip install 'dqdrake[cluster]')"
    )
    out, _ = serial
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        summary = run_campaign(load_campaign(campaign_file), tmp_path, scheduler=address)
    assert summary["complete"] and "Dask scheduler tcp://" in summary["executed_on"]
    assert _metrics(tmp_path) == _metrics(out)


def test_killed_campaign_resumes_without_redoing_or_losing_runs(serial, campaign_file, tmp_path):
    out, _ = serial
    command = [sys.executable, "-m", "dqdrake.cli", "montecarlo", str(campaign_file),
               "--out", str(tmp_path), "--workers", "2"]  # fmt: skip
    # its own session, so that the kill reaches the pool's workers too
    process = subprocess.Popen(
        command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    runs = tmp_path / "runs.jsonl"
    deadline = time.monotonic() + 120.0
    try:
        while time.monotonic() < deadline and process.poll() is None:
            if runs.is_file() and runs.read_text().count("\n") >= 3:
                break
            time.sleep(0.05)
    finally:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    before = _metrics(tmp_path)
    assert 3 <= len(before) < RUNS, "the kill should land in the middle of the campaign"
    log = io.StringIO()
    summary = run_campaign(load_campaign(campaign_file), tmp_path, workers=2, stream=log)
    text = log.getvalue()
    assert f"{len(before)} already in" in text and f"{RUNS - len(before)} to run" in text
    indices = [json.loads(x)["run"] for x in runs.read_text().splitlines()]
    assert sorted(indices) == list(range(RUNS))  # each run exactly once
    assert summary["complete"]
    after = _metrics(tmp_path)
    assert {i: after[i] for i in before} == before  # the runs done before the kill are kept
    assert after == _metrics(out)  # and the whole equals an uninterrupted campaign


def test_nees_probe_gives_simulate_results_and_the_pose_covariance(campaign_file):
    from dqdrake.montecarlo.probe import simulate_with_pose_covariance

    scenario, _ = dispersed_scenario(load_campaign(campaign_file), 3)
    reference = simulate(dispersed_scenario(load_campaign(campaign_file), 3)[0], duration=1.0)
    result, P = simulate_with_pose_covariance(scenario, duration=1.0)
    assert result.metrics == reference.metrics
    assert all(np.array_equal(result.logs[k], reference.logs[k]) for k in reference.logs)
    # the probed covariance's diagonal is the logged one, exactly; P is symmetric to
    # round-off (the Joseph update is symmetric in exact arithmetic) and positive definite
    assert P.shape == (len(result.times), 6, 6)
    diagonal = np.diagonal(P, axis1=1, axis2=2)
    assert np.array_equal(diagonal, result.logs["covariance_diagonal"][:, :6])
    scale = np.max(np.abs(P), axis=(1, 2), keepdims=True)
    assert np.all(np.abs(P - np.transpose(P, (0, 2, 1))) <= 1e-12 * scale)
    assert np.all(np.linalg.eigvalsh(0.5 * (P + np.transpose(P, (0, 2, 1)))) > 0.0)
    campaign = dc.replace(load_campaign(campaign_file), duration=1.0, nees=_nees())
    row = run_one(campaign, 3)
    assert row["metrics"] == reference.metrics
    assert len(row["nees"]["nees"]) == len(result.times) and row["nees"]["t"][0] == 0.0
    assert all(v is not None and v >= 0.0 for v in row["nees"]["nees"])


def _nees():
    from dqdrake.montecarlo.campaign import NeesStudy

    return NeesStudy(settle=0.5)


def test_cli_errors_and_a_scenario_as_a_seeds_only_campaign(tmp_path, capsys):
    from dqdrake.cli import EXIT_BAD_INPUT, main

    assert main(["montecarlo", str(SCENARIO), "--runs", "0"]) == EXIT_BAD_INPUT
    assert "--runs must be a positive integer" in capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text(CAMPAIGN + "  - path: platform.T_maximum\n    normal_sigma: 0.1\n")
    assert main(["montecarlo", str(bad), "--out", str(tmp_path / "o")]) == EXIT_BAD_INPUT
    assert "platform.T_maximum" in capsys.readouterr().err
    code = main(["montecarlo", str(SCENARIO), "--runs", "2", "--duration", "0.2",
                 "--workers", "1", "--out", str(tmp_path / "seeds")])  # fmt: skip
    assert code == 0
    rows = _metrics(tmp_path / "seeds")
    assert sorted(rows) == [0, 1] and rows[0][0] != rows[1][0] and rows[0][2] == {}
