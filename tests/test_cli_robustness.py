"""The dqdrake command in everyday use: output folders never mixed and errors named before the
run, Ctrl-C and SIGTERM keep the run, exit statuses that tell the outcomes apart."""

import errno
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import dqdrake.cli as cli
from dqdrake.cli import EXIT_BAD_INPUT, EXIT_COMPLETED, EXIT_INTERRUPTED, EXIT_STOPPED, main
from dqdrake.output_folder import OutputFolder

ROOT = Path(__file__).parents[1]
RIGID = ROOT / "scenarios" / "rigid_body_sinusoidal_tracking.yaml"
KF1 = ROOT / "scenarios" / "rigid_body_sinusoidal_tracking_velocity_free_kf1.yaml"
PLATFORM = ROOT / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml"
QUICK = ["--duration", "0.5", "--quiet", "--no-plots", "--no-replay"]


def _run(scenario: Path, out: Path, *flags: str) -> int:
    return main(["run", str(scenario), "--out", str(out), *QUICK, *flags])


def _error_line(capsys) -> str:
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dqdrake: error: "), lines
    return lines[0]


@pytest.fixture
def no_simulation(monkeypatch):
    """Fail the test if a run starts: these errors must be found before it."""

    def refuse(*args, **kwargs):
        raise AssertionError("the simulation started")

    monkeypatch.setattr(cli, "simulate", refuse)


def test_out_that_is_a_file_is_refused_before_the_run(tmp_path, capsys, no_simulation):
    (tmp_path / "f").write_text("")
    assert _run(RIGID, tmp_path / "f") == EXIT_BAD_INPUT
    assert f"--out {tmp_path / 'f'} is a file" in _error_line(capsys)


def test_out_under_a_file_is_refused_before_the_run(tmp_path, capsys, no_simulation):
    (tmp_path / "f").write_text("")
    assert _run(RIGID, tmp_path / "f" / "x" / "y") == EXIT_BAD_INPUT
    assert f"lies under {tmp_path / 'f'}, which is a file" in _error_line(capsys)


def test_out_that_cannot_be_written_is_refused_before_the_run(capsys, no_simulation):
    # /proc refuses new files even to root (permission bits alone do not stop root).
    assert _run(RIGID, Path("/proc/dqdrake_out")) == EXIT_BAD_INPUT
    assert "--out /proc/dqdrake_out" in _error_line(capsys)


@pytest.mark.parametrize("duration", ["inf", "nan", "-1", "0"])
def test_non_finite_or_non_positive_duration_flag(duration, capsys, tmp_path, no_simulation):
    assert main(["run", str(RIGID), "--out", str(tmp_path), "--duration", duration]) == 2
    assert "--duration" in _error_line(capsys)


def test_duration_flag_that_could_never_finish(capsys, tmp_path, no_simulation):
    assert main(["run", str(RIGID), "--out", str(tmp_path), "--duration", "1e308"]) == 2
    assert "--duration 1e+308" in _error_line(capsys)


@pytest.mark.parametrize("duration", ["inf", "1e308"])
def test_montecarlo_duration_flag_is_checked(duration, capsys, tmp_path):
    campaign = str(ROOT / "campaigns" / "platform_3dof_vscmg_failure.yaml")
    args = ["montecarlo", campaign, "--duration", duration, "--out", str(tmp_path)]
    assert main(args) == EXIT_BAD_INPUT
    assert "duration" in _error_line(capsys)
    assert not (tmp_path / "runs.csv").exists()


def test_rerun_of_the_same_scenario_replaces_the_folder_whole(tmp_path):
    out = tmp_path / "out"
    assert _run(RIGID, out, "--seed", "3") == EXIT_COMPLETED
    (out / "left_from_the_first_run.png").write_text("old")
    assert _run(RIGID, out, "--seed", "4") == EXIT_COMPLETED
    assert not (out / "left_from_the_first_run.png").exists()
    assert json.loads((out / "summary.json").read_text())["seed"] == 4
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no staging or lock left


def test_another_scenario_is_refused_unless_forced(tmp_path, capsys):
    out = tmp_path / "out"
    assert _run(RIGID, out) == EXIT_COMPLETED
    capsys.readouterr()
    assert _run(KF1, out) == EXIT_BAD_INPUT
    assert "holds a run of another scenario (rigid_body_sinusoidal_tracking)" in _error_line(capsys)
    assert json.loads((out / "summary.json").read_text())["scenario"] == RIGID.stem
    assert _run(KF1, out, "--force") == EXIT_COMPLETED
    assert json.loads((out / "summary.json").read_text())["scenario"] == KF1.stem


def test_folder_of_other_files_is_refused_even_forced(tmp_path, capsys, no_simulation):
    (tmp_path / "notes.txt").write_text("mine")
    assert _run(RIGID, tmp_path, "--force") == EXIT_BAD_INPUT
    assert "not a dqdrake run" in _error_line(capsys)
    assert (tmp_path / "notes.txt").read_text() == "mine"


def test_concurrent_run_on_one_folder_is_refused(tmp_path, capsys, no_simulation):
    out = tmp_path / "out"
    with OutputFolder(out, RIGID.stem):
        assert _run(RIGID, out) == EXIT_BAD_INPUT
        assert f"is being written by another command (pid {os.getpid()})" in _error_line(capsys)
    # Released: a later run may take it.
    with OutputFolder(out, RIGID.stem) as folder:
        assert folder.staging.is_dir()


def test_crash_while_writing_keeps_the_earlier_run(tmp_path, monkeypatch, capsys):
    out = tmp_path / "out"
    assert _run(RIGID, out, "--seed", "3") == EXIT_COMPLETED
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    write = cli.write_run_outputs

    def write_then_crash(result, scenario, folder, *args):
        write(result, scenario, folder, *args)
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))  # as a write on a full disk

    monkeypatch.setattr(cli, "write_run_outputs", write_then_crash)
    assert _run(RIGID, out, "--seed", "4") == EXIT_BAD_INPUT
    # The error names the folder being written.
    assert _error_line(capsys) == f"dqdrake: error: {out}: No space left on device"
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_exchange_fallback_also_replaces_whole(tmp_path, monkeypatch):
    import dqdrake.output_folder as output_folder

    monkeypatch.setattr(output_folder, "_exchange", lambda a, b: False)
    out = tmp_path / "out"
    assert _run(RIGID, out, "--seed", "3") == EXIT_COMPLETED
    (out / "stale.png").write_text("old")
    assert _run(RIGID, out, "--seed", "4") == EXIT_COMPLETED
    assert not (out / "stale.png").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_run_failing_at_t0_stops_cleanly_with_its_outputs(tmp_path):
    bad = tmp_path / "huge_gain.yaml"
    bad.write_text(RIGID.read_text().replace("  kp: 0.2", "  kp: 1.0e+308"))
    out = tmp_path / "out"
    assert main(["run", str(bad), "--out", str(out), "--quiet"]) == EXIT_STOPPED
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "stopped" and "t=0.00" in summary["reason"]
    assert (out / "log.npz").is_file()


def test_infeasible_lp_under_stop_is_reported_as_such_and_logged(tmp_path):
    text = (
        PLATFORM.read_text()
        .replace("  policy: least_violation", "  policy: stop")
        .replace("  K_v: 84.37", "  K_v: 84370.0")
    )
    assert "policy: stop" in text and "K_v: 84370.0" in text
    scenario = tmp_path / "lp_stop.yaml"
    scenario.write_text(text)
    out = tmp_path / "out"
    args = ["run", str(scenario), "--out", str(out), "--duration", "3", "--quiet", "--no-plots"]
    assert main([*args, "--no-replay"]) == EXIT_STOPPED
    summary = json.loads((out / "summary.json").read_text())
    assert "thruster LP infeasible at t=20.00 s" in summary["reason"]
    with np.load(out / "log.npz") as log:
        assert log["t"][-1] == pytest.approx(summary["sim_time_s"])
        assert log["lp_status"][-1, 0] == 0.0  # the infeasible update is in the logs


def _write_run(folder: Path, name: str, log: dict) -> None:
    folder.mkdir()
    (folder / "summary.json").write_text(json.dumps({"scenario": name}))
    np.savez(folder / "log.npz", **log)


def test_compare_overlays_runs_of_any_kind(tmp_path):
    t = np.linspace(0.0, 1.0, 11)
    for i in range(2):
        log = {"t": t, "q_SI": np.tile([1.0, 0, 0, 0], (11, 1)), "gamma": np.ones((11, 4)) * i}
        _write_run(tmp_path / f"p{i}", "platform_x", log)
    args = ["compare", str(tmp_path / "p0"), str(tmp_path / "p1"), "--out", str(tmp_path / "c")]
    assert main(args) == EXIT_COMPLETED
    assert sorted(p.name for p in (tmp_path / "c").iterdir()) == [
        "compare_gamma.png",
        "compare_q_SI.png",
    ]


def test_compare_refuses_a_folder_without_summary(tmp_path, capsys):
    (tmp_path / "run").mkdir()
    np.savez(tmp_path / "run" / "log.npz", t=np.zeros(2))
    assert main(["compare", str(tmp_path / "run"), "--out", str(tmp_path / "c")]) == 2
    assert "needs summary.json and log.npz" in _error_line(capsys)


def test_compare_refuses_runs_with_nothing_in_common(tmp_path, capsys):
    _write_run(tmp_path / "a", "a", {"t": np.zeros(2), "x": np.zeros(2)})
    _write_run(tmp_path / "b", "b", {"t": np.zeros(2), "y": np.zeros(2)})
    assert main(["compare", str(tmp_path / "a"), str(tmp_path / "b")]) == EXIT_BAD_INPUT
    assert "no logged signal in common" in _error_line(capsys)


def test_reproduce_writes_the_runs_outputs(tmp_path, capsys):
    campaign = str(ROOT / "campaigns" / "platform_3dof_vscmg_failure.yaml")
    out = tmp_path / "run3"
    args = ["montecarlo", campaign, "--reproduce", "3", "--duration", "0.2", "--out", str(out)]
    assert main([*args, "--quiet", "--no-replay"]) == EXIT_COMPLETED
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed"
    assert {"log.npz", "diagram.dot"} <= {p.name for p in out.iterdir()}
    assert any(p.suffix == ".png" for p in out.iterdir())
    printed = capsys.readouterr().out
    assert "run 3: seed" in printed and "initial_state.euler_deg" in printed


def test_reproduce_out_of_range_is_named(capsys, tmp_path):
    campaign = str(ROOT / "campaigns" / "platform_3dof_vscmg_failure.yaml")
    assert main(["montecarlo", campaign, "--reproduce", "40", "--out", str(tmp_path)]) == 2
    assert "--reproduce must be a run of the campaign, 0 to 39" in _error_line(capsys)


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signal_stops_the_run_and_keeps_it(tmp_path, signum):
    out = tmp_path / "out"
    command = [sys.executable, "-m", "dqdrake.cli", "run", str(RIGID), "--out", str(out)]
    process = subprocess.Popen(
        [*command, "--no-replay", "--no-plots"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    # The progress line (one per tenth of the run off a terminal) says the run is under way.
    deadline = time.monotonic() + 120.0
    line = ""
    while "10.0%" not in line and time.monotonic() < deadline:
        line = process.stderr.readline()
    process.send_signal(signum)
    _, stderr = process.communicate(timeout=120.0)
    assert process.returncode == EXIT_INTERRUPTED, stderr
    assert "Traceback" not in stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert 30.0 <= summary["sim_time_s"] < 300.0
    with np.load(out / "log.npz") as log:
        assert log["t"][-1] == pytest.approx(summary["sim_time_s"])
    assert summary["metrics"]["final_position_error_m"] is not None


@pytest.mark.parametrize(
    ("status", "code"), [("completed", EXIT_COMPLETED), ("failed", EXIT_BAD_INPUT)]
)
def test_campaign_with_failed_runs_exits_non_zero(tmp_path, monkeypatch, status, code):
    import dqdrake.montecarlo.runner as runner

    monkeypatch.setattr(runner, "run_campaign", lambda *a, **k: {"status": status})
    campaign = str(ROOT / "campaigns" / "platform_3dof_vscmg_failure.yaml")
    assert main(["montecarlo", campaign, "--out", str(tmp_path)]) == code


def test_exit_statuses_are_distinct_and_those_the_docs_document():
    statuses = (EXIT_COMPLETED, EXIT_BAD_INPUT, EXIT_STOPPED, EXIT_INTERRUPTED)
    assert statuses == (0, 2, 3, 130)
    page = (ROOT / "docs" / "guide" / "command_line.rst").read_text()
    table = page.split("Exit statuses\n-------------\n", 1)[1]
    documented = re.findall(r"^   \* - (\d+)$", table, flags=re.M)
    assert documented == [str(s) for s in statuses]


def test_file_system_error_of_any_command_is_one_line(capsys):
    assert main(["diagram", str(RIGID), "--out", "/proc/dqdrake_graphs"]) == EXIT_BAD_INPUT
    assert "/proc/dqdrake_graphs" in _error_line(capsys)


def test_progress_counts_on_the_scenarios_clock_like_its_summary():
    import io

    from dqdrake.cli import ProgressBar
    from dqdrake.scenario import load_scenario, simulate

    scenario = load_scenario(PLATFORM)
    calls = []
    result = simulate(scenario, duration=0.1, progress=lambda *a: calls.append(a))
    t_start = scenario.start_time
    assert t_start > 0.0 and all(call[1:] == (t_start, t_start + 0.1) for call in calls)
    assert calls[-1][0] == pytest.approx(result.sim_time_s) == pytest.approx(t_start + 0.1)
    stream = io.StringIO()
    ProgressBar(stream)(*calls[-1])
    assert f"t = {t_start + 0.1:8.2f} / {t_start + 0.1:.2f} s" in stream.getvalue()


def test_absurd_number_of_runs_is_refused(capsys, tmp_path):
    campaign = str(ROOT / "campaigns" / "platform_3dof_vscmg_failure.yaml")
    assert main(["montecarlo", campaign, "--runs", "10000000", "--out", str(tmp_path)]) == 2
    assert "--runs must be at most 1,000,000" in _error_line(capsys)


def test_out_that_is_the_current_folder_is_refused(tmp_path, monkeypatch, capsys, no_simulation):
    monkeypatch.chdir(tmp_path)
    assert _run(RIGID, Path(".")) == EXIT_BAD_INPUT
    assert "--out . is the current folder" in _error_line(capsys)
    assert _run(RIGID, tmp_path.parent) == EXIT_BAD_INPUT
    assert "holds it" in _error_line(capsys)


def test_out_at_the_root_is_refused(capsys, no_simulation):
    assert _run(RIGID, Path("/")) == EXIT_BAD_INPUT
    assert "root of the file system" in _error_line(capsys)


def test_a_second_campaign_on_one_folder_is_refused(tmp_path, capsys):
    """Two `dqdrake montecarlo` on one --out: the second is refused while the first runs,
    naming its pid, and every run is run and recorded once."""
    out = tmp_path / "campaign"
    args = ["montecarlo", str(PLATFORM), "--runs", "3", "--duration", "4", "--workers", "1",
            "--out", str(out)]  # fmt: skip
    first = subprocess.Popen(
        [sys.executable, "-m", "dqdrake.cli", *args],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    lock = tmp_path / ".campaign.lock"
    deadline = time.monotonic() + 60.0
    while not lock.exists() and first.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    assert lock.exists(), first.communicate()
    assert main(args) == EXIT_BAD_INPUT
    assert f"is being written by another command (pid {first.pid})" in _error_line(capsys)
    _, stderr = first.communicate(timeout=300)
    assert first.returncode == EXIT_COMPLETED, stderr
    rows = [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]
    assert sorted(row["run"] for row in rows) == [0, 1, 2]
    assert not lock.exists()


def test_a_file_that_is_not_utf8_is_named(tmp_path, capsys, no_simulation):
    text = RIGID.read_bytes()
    bad = tmp_path / "latin1.yaml"
    bad.write_bytes(text[:128] + b"\x80" + text[128:])
    assert _run(bad, tmp_path / "out") == EXIT_BAD_INPUT
    assert _error_line(capsys) == (
        f"dqdrake: error: {bad}: not UTF-8 text (byte 0x80 at position 128); save the file as UTF-8"
    )
    campaign = tmp_path / "campaign.yaml"
    campaign.write_bytes(b"scenario: latin1.yaml\nruns: 2\n# caf\xe9\n")
    assert main(["montecarlo", str(campaign), "--out", str(tmp_path / "mc")]) == EXIT_BAD_INPUT
    assert f"{campaign}: not UTF-8 text (byte 0xe9" in _error_line(capsys)
    campaign.write_text("scenario: latin1.yaml\nruns: 2\n")
    assert main(["montecarlo", str(campaign), "--out", str(tmp_path / "mc")]) == EXIT_BAD_INPUT
    assert f"{bad}: not UTF-8 text (byte 0x80" in _error_line(capsys)


def test_diagram_and_compare_name_the_folder_on_a_full_disk(tmp_path, monkeypatch, capsys):
    import dqdrake.analysis.diagram_graph as diagram_graph

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(diagram_graph.Path, "write_text", full)
    out = tmp_path / "graphs"
    assert main(["diagram", str(RIGID), "--out", str(out)]) == EXIT_BAD_INPUT
    assert _error_line(capsys) == f"dqdrake: error: {out}: No space left on device"
