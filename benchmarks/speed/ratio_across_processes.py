"""A platform loop's speed as a fraction of its bare plant, in several fresh processes: each
process builds the loop and the bare plant and advances them in turn, a chunk of simulated
time each, round after round (``timing.paired_rounds``), and gives the median of its per-round
ratios; the processes run one after the other.

One process is not enough on this machine: the same build measures 0.115 in one process and
0.167 in the next, a minute apart, the machine idle (its host's load is not ours to see), and a
slow process slows Python more than the plant's C++. The median over the processes, with the
range, is the figure to quote.

Run: python benchmarks/speed/ratio_across_processes.py [SCENARIO] [--processes N]
     [--rounds N] [--chunk S]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from timing import machine_load  # noqa: E402

MAIN_JOB = "platform_5dof_thrusters_pose_tracking"


def one_process(scenario: str, rounds: int, chunk: float) -> tuple[float, float, float]:
    """(bare RTF, loop RTF, loop / bare): medians over the rounds, in this process."""
    from platform_real_time_factor import SCENARIOS, bare_plant_simulator, loop_simulator
    from timing import paired_rounds

    from dqdrake.scenario import load_scenario

    path = SCENARIOS / f"{scenario}.yaml"
    simulators = {
        "bare": bare_plant_simulator(load_scenario(path)),
        "loop": loop_simulator(load_scenario(path)),
    }
    rtf = paired_rounds(simulators, chunk, rounds)
    ratios = [a / b for a, b in zip(rtf["loop"], rtf["bare"], strict=True)]
    return (statistics.median(rtf["bare"]), statistics.median(rtf["loop"]),
            statistics.median(ratios))  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenario", nargs="?", default=MAIN_JOB)
    parser.add_argument("--processes", type=int, default=5)
    parser.add_argument("--rounds", type=int, default=12, help="rounds per process")
    parser.add_argument("--chunk", type=float, default=1.0, help="simulated seconds per turn")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(*one_process(args.scenario, args.rounds, args.chunk))
        return
    print(machine_load(), flush=True)
    print(f"{args.scenario}: {args.processes} processes, {args.rounds} rounds of {args.chunk} s")
    print("| process | bare RTF | loop RTF | loop / bare |\n|---|---|---|---|")
    ratios = []
    for i in range(args.processes):
        command = [sys.executable, __file__, args.scenario, "--child",
                   "--rounds", str(args.rounds), "--chunk", str(args.chunk)]  # fmt: skip
        out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
        bare, loop, ratio = map(float, out.split()[-3:])
        ratios.append(ratio)
        print(f"| {i + 1} | {bare:.1f} | {loop:.2f} | {ratio:.4f} |", flush=True)
    print(f"median {statistics.median(ratios):.4f} (range {min(ratios):.4f} to "
          f"{max(ratios):.4f})")  # fmt: skip
    print(machine_load())


if __name__ == "__main__":
    main()
