"""The dqdrake command: list, run (outputs of the shape the guide's command-line page gives),
diagram, bad input."""

import json
from pathlib import Path

import numpy as np
import pytest

from dqdrake.cli import EXIT_BAD_INPUT, EXIT_STOPPED, main

ROOT = Path(__file__).parents[1]
SCENARIO = ROOT / "scenarios" / "rigid_body_sinusoidal_tracking_velocity_free_kf1.yaml"


def test_list_shows_every_shipped_scenario(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for path in (ROOT / "scenarios").glob("*.yaml"):
        assert path.name in out


def test_run_writes_summary_log_plots_and_diagram(tmp_path, capsys):
    assert (
        main(["run", str(SCENARIO), "--out", str(tmp_path), "--duration", "2", "--seed", "7"]) == 0
    )
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert set(summary) == {
        "scenario",
        "seed",
        "status",
        "reason",
        "sim_time_s",
        "wall_time_s",
        "metrics",
    }
    assert summary["scenario"] == SCENARIO.stem and summary["seed"] == 7
    assert summary["status"] == "completed" and summary["reason"] is None
    assert summary["sim_time_s"] == 2.0
    assert all(
        k.endswith(("_m", "_deg", "_m_s", "_deg_s", "_n", "_n_m")) for k in summary["metrics"]
    )
    log = np.load(tmp_path / "log.npz")
    assert log["t"][0] == 0.0 and log["t"][-1] == 2.0
    assert log["pose"].shape == (len(log["t"]), 8)
    for name in ("relative_pose.png", "relative_velocity.png", "control.png", "diagram.dot"):
        assert (tmp_path / name).stat().st_size > 0
    assert (tmp_path / "replay.html").read_text().startswith("<!DOCTYPE html>")
    report = (tmp_path / "report.html").read_text()
    for name in ("relative_pose.png", "control.png", "replay.html", "final_position_error_m"):
        assert name in report
    out = capsys.readouterr().out
    assert "final_position_error_m" in out


def test_run_without_plots(tmp_path):
    assert (
        main(
            [
                "run",
                str(SCENARIO),
                "--out",
                str(tmp_path),
                "--duration",
                "0.5",
                "--no-plots",
                "--quiet",
            ]
        )
        == 0
    )
    assert not (tmp_path / "control.png").exists()
    assert (tmp_path / "summary.json").exists()


def test_diagram_all_writes_one_graph_per_scenario(tmp_path):
    assert main(["diagram", "--all", "--out", str(tmp_path)]) == 0
    for path in (ROOT / "scenarios").glob("*.yaml"):
        assert (tmp_path / f"{path.stem}.dot").exists()


def test_bad_scenario_is_one_clear_error(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(SCENARIO.read_text().replace("kf: 1.0", "kf: -1.0"))
    assert main(["run", str(bad), "--out", str(tmp_path / "out")]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert err.strip().splitlines() == [
        f"dqdrake: error: {bad}: controller.kf must be positive, got -1.0"
    ]


def test_compare_overlays_runs(tmp_path):
    runs = []
    for name in (
        "rigid_body_sinusoidal_tracking",
        "rigid_body_sinusoidal_tracking_velocity_free_kf1",
    ):
        out = tmp_path / name
        scenario = ROOT / "scenarios" / f"{name}.yaml"
        assert (
            main(
                [
                    "run",
                    str(scenario),
                    "--out",
                    str(out),
                    "--duration",
                    "1",
                    "--no-plots",
                    "--no-replay",
                    "--quiet",
                ]
            )
            == 0
        )
        runs.append(str(out))
    assert main(["compare", *runs, "--out", str(tmp_path / "cmp")]) == 0
    for name in (
        "compare_relative_pose.png",
        "compare_relative_velocity.png",
        "compare_control.png",
    ):
        assert (tmp_path / "cmp" / name).stat().st_size > 10_000
    assert main(["compare", str(tmp_path), "--out", str(tmp_path / "cmp")]) == EXIT_BAD_INPUT


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # the blow-up is the point
def test_stopped_run_still_writes_its_summary(tmp_path):
    bad = tmp_path / "divergent.yaml"
    text = SCENARIO.read_text().replace("kf: 1.0", "kf: 1000.0")
    bad.write_text(text.replace("integrator: runge_kutta5", "integrator: explicit_euler"))
    assert (
        main(["run", str(bad), "--out", str(tmp_path / "out"), "--duration", "20", "--quiet"])
        == EXIT_STOPPED
    )
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["status"] == "stopped" and "t=" in summary["reason"]
    assert summary["sim_time_s"] < 20.0 and summary["metrics"]


# One shipped scenario of each kind (a platform scenario with thrusters and a filter, one with
# branches, two controllers, an IMU filter).
ONE_PER_KIND = [
    "platform_5dof_thrusters_pose_tracking",
    "platform_3dof_balancing",
    "orbit_velocity_free_vs_dq_mekf",
    "quadrotor_large_reorientation",
    "filter_bench_case2_imu",
]


@pytest.mark.parametrize("name", ONE_PER_KIND)
def test_run_writes_the_unit_and_frame_of_every_logged_array(name, tmp_path):
    path = ROOT / "scenarios" / f"{name}.yaml"
    args = ["run", str(path), "--out", str(tmp_path), "--duration", "1"]
    assert main([*args, "--quiet", "--no-plots", "--no-replay"]) == 0
    units = json.loads((tmp_path / "log_units.json").read_text())
    with np.load(tmp_path / "log.npz") as log:
        assert set(units) == set(log.files)
    assert units["t"] == {"quantity": "the sample times of every log", "unit": "s",
                          "frame": "the scenario's clock"}  # fmt: skip
    for entry in units.values():
        assert entry is not None and set(entry) == {"quantity", "unit", "frame"}
        assert all(entry.values())
    report = (tmp_path / "report.html").read_text()
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["metrics"] and "no definition" not in report
    assert report.count('<td class="definition">') == len(summary["metrics"])
