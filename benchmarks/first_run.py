"""Cold against warm ``afsmc-pin run``: the first run on a machine (empty kernel cache) and the
next ones (kernels loaded from the disk cache), side by side.

Each round runs ``afsmc-pin run --no-plots --quiet CONFIG`` in fresh processes: twice with
the same new, empty ``NUMBA_CACHE_DIR`` and no shipped kernels
(``AFSMC_PIN_PREBUILT_KERNELS=``): the first run compiles (cold), the second loads (warm);
then, if the package holds kernels compiled ahead of time (``afsmc_pin/prebuilt_kernels``,
``python benchmarks/prebuild_kernels.py``), once more with another empty cache: a fresh
machine's first run with a wheel built after them. Prints each round, then a markdown table
of the medians: wall and CPU times, the compile time metrics.json reports, each against the
warm run, and the load average (the machine may be shared).

    python benchmarks/first_run.py [--rounds 3] [CONFIG]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: where the package's kernels compiled ahead of time are, if it has them
PREBUILT = Path(__file__).resolve().parent.parent / "afsmc_pin" / "prebuilt_kernels"


def timed_run(
    config: list[str], cache: str, out: Path, prebuilt: bool = False
) -> tuple[float, float, float]:
    """(wall [s], CPU of the child [s], its metrics' compile, building included [s]) of a run."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "afsmc_pin.cli", "run", *config, "--no-plots", "--quiet",
         "--out", str(out)],
        env={**os.environ, "NUMBA_CACHE_DIR": cache,
             "AFSMC_PIN_PREBUILT_KERNELS": str(PREBUILT) if prebuilt else ""},
        check=False, capture_output=True,
    )  # fmt: skip
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    metrics = json.loads((out / "metrics.json").read_text())
    compiled = metrics.get("compile_time_s", 0.0) + metrics.get("build_compile_time_s", 0.0)
    return wall, cpu, float(compiled)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", nargs="?", default=None)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    config = [args.config] if args.config else []
    shipped = PREBUILT.is_dir()
    kinds = ["cold, compiling", "warm"] + (["cold, prebuilt kernels"] if shipped else [])
    rows: dict[str, list[tuple[float, float, float]]] = {kind: [] for kind in kinds}
    loads = []
    with tempfile.TemporaryDirectory() as scratch:
        for round_ in range(args.rounds):
            cache = tempfile.mkdtemp(dir=scratch)
            loads.append(os.getloadavg()[0])
            runs = {
                "cold, compiling": timed_run(config, cache, Path(scratch) / f"cold{round_}"),
                "warm": timed_run(config, cache, Path(scratch) / f"warm{round_}"),
            }
            if shipped:
                fresh = tempfile.mkdtemp(dir=scratch)
                runs["cold, prebuilt kernels"] = timed_run(
                    config, fresh, Path(scratch) / f"prebuilt{round_}", prebuilt=True
                )
            warm = runs["warm"]
            for kind, (wall, cpu, compiled) in runs.items():
                rows[kind].append((wall, cpu, compiled))
                print(
                    f"round {round_ + 1}, {kind}: {wall:.1f} s wall ({cpu:.1f} s CPU, "
                    f"compile {compiled:.1f} s): {wall / warm[0]:.1f}x the warm wall, "
                    f"{cpu / warm[1]:.1f}x its CPU",
                    flush=True,
                )
    median = statistics.median
    warm_wall, warm_cpu = median(r[0] for r in rows["warm"]), median(r[1] for r in rows["warm"])
    print(f"\nmedians of {args.rounds} rounds, load average {min(loads):.1f}-{max(loads):.1f}:\n")
    print("| run | wall [s] | CPU [s] | compile [s] | wall / warm | CPU / warm |")
    print("| --- | --- | --- | --- | --- | --- |")
    for kind in kinds:
        wall = median(r[0] for r in rows[kind])
        cpu = median(r[1] for r in rows[kind])
        compiled = median(r[2] for r in rows[kind])
        print(
            f"| {kind} | {wall:.1f} | {cpu:.1f} | {compiled:.1f} | "
            f"{wall / warm_wall:.1f}x | {cpu / warm_cpu:.1f}x |"
        )


if __name__ == "__main__":
    main()
