"""A scenario kind that dqdrake does not ship, added by another package through the
``dqdrake.kinds`` entry points (tests/scenario/external_kind: the package and its dist-info),
runs through the command line as a shipped kind does, and is unknown without that package."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).parent / "external_kind"


def _dqdrake(*args, with_kind: bool, cwd: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    if with_kind:
        env["PYTHONPATH"] = os.pathsep.join(filter(None, (str(HERE), env.get("PYTHONPATH"))))
    return subprocess.run(
        [sys.executable, "-m", "dqdrake.cli", *args],
        capture_output=True, text=True, env=env, cwd=cwd, check=False,
    )  # fmt: skip


def test_a_kind_from_another_package_runs(tmp_path):
    out = tmp_path / "run"
    done = _dqdrake("run", str(HERE / "spring_mass.yaml"), "--out", str(out), "--no-plots",
                    "--no-replay", with_kind=True, cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["sim_time_s"] == 3.0
    # x(t) = x_0 cos(omega t), omega = sqrt(k / m) = 2 rad/s; RK5 at accuracy 1e-12.
    assert math.isclose(summary["metrics"]["final_position_m"], 0.1 * math.cos(6.0), abs_tol=1e-9)
    assert abs(summary["metrics"]["energy_drift_j"]) < 1e-10
    assert (out / "log.npz").is_file()


def test_without_its_package_the_kind_is_unknown(tmp_path):
    done = _dqdrake("run", str(HERE / "spring_mass.yaml"), "--out", str(tmp_path / "run"),
                    with_kind=False, cwd=tmp_path)  # fmt: skip
    assert done.returncode != 0
    assert "kind must be one of" in done.stderr and "'spring_mass'" in done.stderr
    assert "platform" in done.stderr and "orbit" in done.stderr
