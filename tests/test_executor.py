"""The study executor: order-independent results, dead workers' tasks rerun, no orphans."""

from __future__ import annotations

import os
import signal
import sys

import pytest

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.executor import ExecutorError, Task, make_executor
from afsmc_pin.experiments.process_executor import ProcessExecutor
from afsmc_pin.experiments.serial_executor import SerialExecutor


def square(x):
    return x * x


def die_once(x, marker):
    """Kill this worker process the first time task 2 runs (the marker says it did)."""
    if x == 2 and not os.path.exists(marker):
        open(marker, "w").close()
        os.kill(os.getpid(), signal.SIGKILL)
    return x * x


def always_die(x):
    os.kill(os.getpid(), signal.SIGKILL)


def stamp_times(x, directory):
    import time

    start = time.monotonic()
    time.sleep(0.2)
    with open(os.path.join(directory, f"{x}.txt"), "w") as f:
        f.write(f"{start} {time.monotonic()}")
    return x


def test_a_pool_runs_the_first_task_of_each_kernel_family_before_the_others(tmp_path):
    # Families a (tasks 0, 2, 3) and b (1, 4): 0 and 1 compile, the others load the kernels.
    keys = ["a", "b", "a", "a", "b"]
    tasks = [Task(stamp_times, (i, str(tmp_path)), key) for i, key in enumerate(keys)]
    with ProcessExecutor(2) as executor:
        assert sorted(index for index, _ in executor.run(tasks)) == list(range(5))
    times = {i: [float(v) for v in (tmp_path / f"{i}.txt").read_text().split()] for i in range(5)}
    first_wave_end = max(times[0][1], times[1][1])
    assert all(times[i][0] >= first_wave_end for i in (2, 3, 4))


def test_every_executor_yields_each_task_once_with_its_index():
    tasks = [Task(square, (i,)) for i in range(7)]
    with SerialExecutor() as serial:
        assert list(serial.run(tasks)) == [(i, i * i) for i in range(7)]
    with ProcessExecutor(2) as pool:
        assert sorted(pool.run(tasks)) == [(i, i * i) for i in range(7)]


def test_a_killed_pool_worker_has_its_tasks_rerun_with_no_duplicate(tmp_path):
    tasks = [Task(die_once, (i, str(tmp_path / "died"))) for i in range(8)]
    with ProcessExecutor(2) as pool:
        results = list(pool.run(tasks))
    assert (tmp_path / "died").exists()
    assert sorted(results) == [(i, i * i) for i in range(8)]


def test_workers_that_keep_dying_stop_the_study_with_an_error():
    with ProcessExecutor(2) as pool, pytest.raises(ExecutorError, match="died"):
        list(pool.run([Task(always_die, (i,)) for i in range(3)]))


def test_a_killed_dask_worker_has_its_tasks_rerun_elsewhere(tmp_path):
    pytest.importorskip("distributed")
    import cloudpickle

    # The LocalCluster's workers cannot import this test module: send the function by value.
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    try:
        tasks = [Task(die_once, (i, str(tmp_path / "died"))) for i in range(8)]
        with make_executor(2, dask=True) as executor:
            results = list(executor.run(tasks))
    finally:
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    assert (tmp_path / "died").exists()
    assert sorted(results) == [(i, i * i) for i in range(8)]


def test_bad_executor_arguments_are_config_errors():
    with pytest.raises(ConfigError, match="--workers"):
        make_executor(0)
    with pytest.raises(ConfigError, match="--scheduler"):
        make_executor(1, scheduler="localhost")


def test_tasks_go_to_an_existing_scheduler_which_outlives_the_executor():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        executor = make_executor(1, scheduler=cluster.scheduler_address)
        assert cluster.scheduler_address in executor.description
        with executor:
            assert sorted(executor.run([Task(square, (i,)) for i in range(5)])) == [
                (i, i * i) for i in range(5)
            ]
        assert cluster.status.name == "running"
