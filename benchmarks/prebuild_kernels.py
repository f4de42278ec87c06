"""Compile the kernels a run needs ahead of time, for a generic CPU, into the package.

Run before ``pip wheel .``: a wheel built after it ships ``afsmc_pin/prebuilt_kernels``
(package data), and a fresh machine's first ``afsmc-pin run`` loads its kernels from there
instead of compiling them (:class:`afsmc_pin.compiled.KernelCache`). Each case below runs
for a few control steps in a child process with ``NUMBA_CPU_NAME=generic`` (x86-64 with
no ISA extension: the code runs on any CPU of the architecture) and an empty
``NUMBA_CACHE_DIR``; that cache, without its source digests, becomes the package's. The
shipped kernels are valid for this Python, this numba and this exact source (the module
stamps): anything else compiles as before. ``afsmc_pin/prebuilt_kernels`` is not in git.

    python benchmarks/prebuild_kernels.py [--out afsmc_pin/prebuilt_kernels]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "afsmc_pin" / "configs"
#: The controllers of the registry, each on the paper's arm (the run configs cover the rest).
CONTROLLERS = ("afsmc", "smc1", "smc2", "ideal", "hybrid_pid", "impedance")
#: A few control steps compile every kernel of a run (the plant, the controller, the log).
SHORT = "simulation.duration=0.01"

CASE = """
import json, sys
from afsmc_pin.exceptions import AfsmcError
from afsmc_pin.experiments import load_config, run_experiment
for path, overrides in json.loads(sys.argv[1]):
    try:
        config, base_dir = load_config(path, overrides)
    except AfsmcError as error:  # not a run's config (a figure's, a study's)
        print("skipped", path, error, flush=True)
        continue
    try:
        run_experiment(config, base_dir, plots=False)
    except AfsmcError:  # an event after the short run's end: the whole run
        config, base_dir = load_config(path, overrides[1:])
        run_experiment(config, base_dir, plots=False)
    print("compiled", path, *overrides, flush=True)
from afsmc_pin.cli import main  # and what afsmc-pin bench adds (its timing loops)
main(["bench", sys.argv[2], "--duration", "0.01", "--calls", "10", "--repeats", "10",
      "--no-startup"])
"""


def cases() -> list[tuple[str, list[str]]]:
    """(config path, overrides) of each run compiled: every shipped run config, each controller."""
    runs = [
        (str(path), [SHORT])
        for folder in ("paper", "arms", "events")
        for path in sorted((CONFIGS / folder).rglob("*.yaml"))
    ]
    nominal = str(CONFIGS / "paper" / "nominal.yaml")
    return runs + [(nominal, [SHORT, f"controller.type={name}"]) for name in CONTROLLERS]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "afsmc_pin" / "prebuilt_kernels")
    args = parser.parse_args()
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as cache:
        environment = {
            **os.environ,
            "NUMBA_CACHE_DIR": cache,
            "NUMBA_CPU_NAME": "generic",
            "NUMBA_CPU_FEATURES": "",
            "AFSMC_PIN_PREBUILT_KERNELS": "",  # compile everything, load nothing shipped
            "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
        }
        subprocess.run(
            [
                sys.executable,
                "-c",
                CASE,
                json.dumps(cases()),
                str(CONFIGS / "paper" / "nominal.yaml"),
            ],
            env=environment,
            check=True,
        )
        built = Path(cache) / "afsmc_pin"
        (built / "sources.json").unlink(missing_ok=True)
        shutil.rmtree(args.out, ignore_errors=True)
        shutil.copytree(built, args.out)
    files = [path for path in args.out.rglob("*") if path.is_file()]
    size = sum(path.stat().st_size for path in files) / 1e6
    print(
        f"{len(files)} files ({size:.1f} MB) in {args.out}, "
        f"{time.perf_counter() - start:.0f} s; load average {os.getloadavg()[0]:.1f}"
    )


if __name__ == "__main__":
    main()
