"""Where a cold ``afsmc-pin run`` spends its compile: per kernel, per phase, kernel or callee.

Runs ``afsmc-pin run --no-plots --quiet [ARGS]`` in this process with an empty
``NUMBA_CACHE_DIR`` and no shipped kernels, and prints, from numba's event API
(``numba:compile`` events) and timers around numba's and LLVM's phases (CPU seconds of this
process):

- each compile started from Python (a *top-level* kernel; the kernels it calls compile
  inside it), when it started, its wall and CPU time;
- the kernels whose own compile (callees left out) took longest;
- the CPU time of each phase, split into top-level kernels and their callees (*nested*):
  numba's typing and lowering (Python), LLVM's function and module passes, machine code,
  the cache.

    python benchmarks/compile_profile.py [RUN ARGS ...]
"""

from __future__ import annotations

import collections
import functools
import os
import sys
import tempfile
import time
from typing import Any

os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="afsmc-compile-profile-")
os.environ["AFSMC_PIN_PREBUILT_KERNELS"] = ""

import numba.core.event as event  # noqa: E402
from numba.core import caching, codegen, typed_passes  # noqa: E402

START = time.perf_counter()
compiles: list[dict[str, Any]] = []
open_compiles: list[dict[str, Any]] = []
phases: dict[tuple[str, str], float] = collections.defaultdict(float)
open_phases: list[float] = []


class CompileTree(event.Listener):
    """Each compile: name, start, wall and CPU, its callees' share, its depth."""

    def on_start(self, ev: Any) -> None:
        function = ev.data["dispatcher"].py_func
        open_compiles.append({
            "name": f"{function.__module__.rsplit('.', 1)[-1]}.{function.__qualname__}",
            "start": time.perf_counter() - START, "cpu0": time.process_time(),
            "depth": len(open_compiles), "callees": 0.0,
        })  # fmt: skip

    def on_end(self, ev: Any) -> None:
        node = open_compiles.pop()
        node["wall"] = time.perf_counter() - START - node["start"]
        node["cpu"] = time.process_time() - node.pop("cpu0")
        if open_compiles:
            open_compiles[-1]["callees"] += node["wall"]
        compiles.append(node)


def timed(owner: Any, name: str, label: str, after: bool = False) -> None:
    """Add the CPU time of ``owner.name`` (its timed callees left out) to ``phases``.

    ``after``: called after its compile's event ended (numba writes the cache then).
    """
    original = getattr(owner, name)

    @functools.wraps(original)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        start = time.process_time()
        open_phases.append(0.0)
        try:
            return original(*args, **kwargs)
        finally:
            spent = time.process_time() - start
            inner = open_phases.pop()
            depth = len(open_compiles) + after
            phases[label, "top-level" if depth <= 1 else "nested"] += spent - inner
            if open_phases:
                open_phases[-1] += spent

    setattr(owner, name, wrapper)


def main() -> None:
    event.register("numba:compile", CompileTree())
    timed(typed_passes.NopythonTypeInference, "run_pass", "numba typing")
    timed(typed_passes.NativeLowering, "run_pass", "numba lowering (Python, LLVM IR text)")
    timed(codegen.CPUCodeLibrary, "_optimize_functions", "LLVM function passes")
    timed(codegen.CPUCodeLibrary, "_optimize_final_module", "LLVM module passes")
    timed(codegen.JITCodeLibrary, "_finalize_specific", "LLVM machine code")
    timed(codegen.CPUCodeLibrary, "finalize", "LLVM linking, verifying")
    timed(caching.Cache, "save_overload", "cache writes", after=True)
    timed(caching.Cache, "load_overload", "cache lookups")
    from afsmc_pin.cli import main as cli

    out = tempfile.mkdtemp(prefix="afsmc-compile-profile-run-")
    cpu0 = time.process_time()
    cli(["run", "--no-plots", "--quiet", "--out", out, *sys.argv[1:]])
    wall, cpu = time.perf_counter() - START, time.process_time() - cpu0
    top = sorted((node for node in compiles if node["depth"] == 0), key=lambda n: n["start"])
    print(
        f"\nrun: {wall:.1f} s wall, {cpu:.1f} s CPU; {len(top)} top-level compiles "
        f"{sum(n['wall'] for n in top):.1f} s wall, {sum(n['cpu'] for n in top):.1f} s CPU "
        f"({len(compiles)} compiles in all); load average {os.getloadavg()[0]:.1f}"
    )
    for node in top:
        print(f"  at {node['start']:5.1f} s: {node['wall']:5.1f} s ({node['cpu']:5.1f} CPU) "
              f"{node['name']}")  # fmt: skip
    print("own compile, callees left out (wall [s]), the 12 longest:")
    for node in sorted(compiles, key=lambda n: n["callees"] - n["wall"])[:12]:
        print(f"  {node['wall'] - node['callees']:5.2f}  depth {node['depth']}  {node['name']}")
    print("CPU [s] by phase:")
    for (label, where), seconds in sorted(phases.items(), key=lambda item: -item[1]):
        print(f"  {seconds:5.1f}  {label}, {where}")
    print(f"  {cpu - sum(phases.values()):5.1f}  the rest (imports, Pinocchio, the run itself)")


if __name__ == "__main__":
    main()
