"""Why ``compute_torque`` costs more inside a foreign loop than back to back, in numbers.

Run: ``python benchmarks/loop_slowdown.py [--calls 3000] [--config PANDA]``. One process,
one controller (the Panda's AFSMC from ``load_controller``), the scenarios interleaved in
rounds (the machine may be shared: compare the medians of one run, not across runs). Each
scenario times only ``compute_torque`` (``perf_counter`` around the call) and reports
p50 / p99 [µs]:

- *back to back*: one call after another, the same arrays (what ``afsmc-pin bench`` does);
- *paced, sleeping*: one call per millisecond of wall clock, ``time.sleep`` in between (the
  core idles: caches and branch predictors go cold, the CPU may clock down);
- *paced, spinning*: the same pace, busy-waiting in between (the core stays busy, on our
  data only);
- *after other work*: back to back, but 2 MB of other memory written between calls (what a
  physics step or a driver's own work does to the caches);
- *new arrays each call*: q, q̇ and the wrench built from Python lists at every call (a
  driver that copies its state into fresh arrays);
- *read-only arrays*: q, q̇ and the wrench read-only (what some drivers hand out; Drake's
  outputs): converted once per call at the boundary;
- *strided arrays*: views of a larger state vector (``state[0:14:2]``);
- *garbage collector busy*: back to back, with 2000 short-lived Python objects made between
  calls and the collector enabled (``gc.disable()`` in a loop removes it);
- *t off the grid*: back to back, t = k·Δt plus up to ±10 µs of clock jitter.
"""

from __future__ import annotations

import argparse
import gc
import statistics
import time
from collections.abc import Callable

import numpy as np

from afsmc_pin import load_controller
from afsmc_pin.experiments.config import PROJECT_ROOT

PANDA = PROJECT_ROOT / "configs" / "arms" / "example_robot_data" / "panda.yaml"
BELIEFS = [
    "estimates.stiffness=1.0e4",
    "estimates.surface={type: plane, point: [0.18259, -0.027103, 0.552951], "
    "normal: [0.0646, 0.114, 0.9914]}",
]


def _timed_calls(
    controller,
    arguments: Callable[[int], tuple],
    calls: int,
    between: Callable[[int], None],
    jitter: np.ndarray,
) -> np.ndarray:
    """Durations [µs] of ``calls`` calls of compute_torque(*arguments(k)), then between(k)."""
    clock = time.perf_counter
    samples = np.empty(calls)
    period = controller.period
    for k in range(calls):
        q, v, wrench = arguments(k)
        t = k * period + jitter[k]
        start = clock()
        controller.compute_torque(t, q, v, wrench)
        samples[k] = (clock() - start) * 1e6
        between(k)
    return samples


def scenarios(q0: np.ndarray, period: float) -> dict[str, tuple[Callable, Callable]]:
    """Name → (arguments of call k, what happens after call k)."""
    n = q0.size
    q, v, wrench = q0.copy(), np.zeros(n), np.array([0.0, 0.0, -5.0])
    frozen = [array.copy() for array in (q, v, wrench)]
    for array in frozen:
        array.flags.writeable = False
    state = np.zeros(4 * n)
    state[0 : 2 * n : 2] = q
    strided = (state[0 : 2 * n : 2], state[2 * n : 4 * n : 2], wrench)
    other = np.zeros(2**18)  # 2 MB
    lists = (q.tolist(), v.tolist(), wrench.tolist())

    def same(k):
        return q, v, wrench

    def nothing(k):
        return None

    def pace(spin: bool):
        deadline = [time.perf_counter()]

        def wait(k):
            deadline[0] += period
            if spin:
                while time.perf_counter() < deadline[0]:
                    pass
            else:
                remaining = deadline[0] - time.perf_counter()
                if remaining > 0:
                    time.sleep(remaining)

        return wait

    def work(k):
        other[:] = k

    def garbage(k):
        [{"k": i} for i in range(2000)]

    return {
        "back to back": (same, nothing),
        "paced, sleeping": (same, pace(spin=False)),
        "paced, spinning": (same, pace(spin=True)),
        "after other work (2 MB written)": (same, work),
        "new arrays each call": (lambda k: tuple(np.array(x) for x in lists), nothing),
        "read-only arrays": (lambda k: tuple(frozen), nothing),
        "strided arrays": (lambda k: strided, nothing),
        "garbage collector busy": (same, garbage),
        "t off the grid (±10 µs)": (same, nothing),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=3000, help="calls per scenario and round")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--config", default=str(PANDA))
    args = parser.parse_args()
    setup = load_controller(args.config, BELIEFS)
    controller = setup.controller
    cases = scenarios(setup.q0, controller.period)
    samples: dict[str, list[np.ndarray]] = {name: [] for name in cases}
    on_grid = np.zeros(args.calls)
    off_grid = np.random.default_rng(0).uniform(-1e-5, 1e-5, args.calls)
    for _ in range(args.rounds):
        for name, (arguments, between) in cases.items():
            controller.reset()
            jitter = off_grid if name.startswith("t off") else on_grid
            samples[name].append(_timed_calls(controller, arguments, args.calls, between, jitter))
    base = statistics.median(float(np.median(s)) for s in samples["back to back"])
    print(f"`python benchmarks/loop_slowdown.py --calls {args.calls} --rounds {args.rounds}`")
    print()
    print("| scenario | p50 [µs] | p99 [µs] | p50 / back to back |")
    print("| --- | --- | --- | --- |")
    for name, rounds in samples.items():
        p50 = statistics.median(float(np.median(s)) for s in rounds)
        p99 = statistics.median(float(np.percentile(s, 99)) for s in rounds)
        print(f"| {name} | {p50:.1f} | {p99:.1f} | {p50 / base:.2f} |")
    gc.collect()


if __name__ == "__main__":
    main()
