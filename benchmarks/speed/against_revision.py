"""The platform loops of the working tree against those of an earlier git revision, in one
process: each scenario's loop as built by the revision, as built now, and its bare plant,
advanced in turn, a chunk of simulated time each, round after round (see ``timing.py``), with
the ratio of each loop to the bare plant (medians over the rounds) and the median of the
per-round ratios of the new loop's speed to the old one's, with their quartiles.

Two runs of ``speed_table.py`` a few minutes apart do not compare: this machine's speed drifts
by tens of percent between them, and not alike for the plant's C++ and for Python. Here the
revision's ``src/dqdrake`` is exported (``git archive``) into a temporary folder as the
package ``dqdrake_then``, its imports renamed, and its scenario kinds registered by hand (they
are entry points of the installed package only), so that both versions run side by side.

Run: python benchmarks/speed/against_revision.py REVISION [--only SUBSTRING] [--rounds N]
     [--chunk S]
"""

from __future__ import annotations

import argparse
import copy
import importlib
import io
import re
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))

from platform_real_time_factor import bare_plant_simulator  # noqa: E402
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator  # noqa: E402
from timing import machine_load, paired_rounds, quartiles  # noqa: E402

THEN = "dqdrake_then"
KINDS = {
    "platform.scenario": "PLATFORM",
    "platform.balancing.scenario": "BALANCING",
    "orbit.scenario": "ORBIT",
    "quadrotor.scenario": "QUADROTOR",
    "filter_bench.scenario": "FILTER_BENCH",
}
_IMPORT = re.compile(r"\b(from|import) dqdrake\b")


def export_revision(revision: str, folder: Path) -> None:
    """``src/dqdrake`` of ``revision`` as ``folder/dqdrake_then``, its imports renamed."""
    archive = subprocess.run(
        ["git", "-C", str(ROOT), "archive", revision, "src/dqdrake"],
        check=True,
        capture_output=True,
    ).stdout
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(folder, filter="data")
    package = folder / THEN
    (folder / "src" / "dqdrake").rename(package)
    for path in package.rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        text = _IMPORT.sub(rf"\1 {THEN}", text).replace("dqdrake.", f"{THEN}.")
        path.write_text(text, encoding="utf-8")


def register_kinds(package: str) -> None:
    registry = importlib.import_module(f"{package}.scenario.registry")
    for module, name in KINDS.items():
        module = importlib.import_module(f"{package}.{module}")
        if hasattr(module, name):
            registry.register_kind(getattr(module, name))


def loop_simulator(package: str, path: Path) -> tuple[Simulator, object]:
    """The scenario's loop as ``package`` builds it, initialized, and its scenario."""
    scenario = importlib.import_module(f"{package}.scenario").load_scenario(path)
    kind = importlib.import_module(f"{package}.scenario.registry").kind_of(scenario)
    config = importlib.import_module(f"{package}.scenario.simulation_config")
    diagram = kind.build_diagram(copy.deepcopy(scenario))
    simulator = Simulator(diagram, diagram.CreateDefaultContext())
    ApplySimulatorConfig(config.simulator_config(scenario), simulator)
    simulator.Initialize()
    return simulator, scenario


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("revision", help="a git revision of this repository, e.g. HEAD~3")
    parser.add_argument("--only", default="", help="only scenarios whose name contains this")
    parser.add_argument("--rounds", type=int, default=30, help="rounds per scenario")
    parser.add_argument("--chunk", type=float, default=0.5, help="simulated seconds per turn")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        export_revision(args.revision, Path(folder))
        sys.path.insert(0, folder)
        register_kinds(THEN)
        print(machine_load(), flush=True)
        print(f"| scenario | bare RTF | {args.revision}: loop RTF, / bare | now: loop RTF, / bare "
              f"| now / {args.revision} (quartiles) |\n|---|---|---|---|---|")  # fmt: skip
        for path in sorted((ROOT / "scenarios").glob("platform_*.yaml")):
            if args.only not in path.stem or "balancing" in path.stem:
                continue  # the balancing kind has no bare-plant reference
            now, scenario = loop_simulator("dqdrake", path)
            then, _ = loop_simulator(THEN, path)
            rtf = paired_rounds(
                {"bare": bare_plant_simulator(scenario), "then": then, "now": now},
                args.chunk,
                args.rounds,
            )
            ratio = {k: [a / b for a, b in zip(rtf[k], rtf["bare"], strict=True)] for k in rtf}
            gain = quartiles([a / b for a, b in zip(rtf["now"], rtf["then"], strict=True)])
            (_, t, _), (_, n, _) = quartiles(rtf["then"]), quartiles(rtf["now"])
            print(f"| {path.stem} | {quartiles(rtf['bare'])[1]:.1f} "
                  f"| {t:.2f}, {quartiles(ratio['then'])[1]:.4f} "
                  f"| {n:.2f}, {quartiles(ratio['now'])[1]:.4f} "
                  f"| {gain[1]:.3f} ({gain[0]:.3f} to {gain[2]:.3f}) |", flush=True)  # fmt: skip
        print(machine_load())


if __name__ == "__main__":
    main()
