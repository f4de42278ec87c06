"""The study executor: order-independent results, dead workers' tasks rerun, no orphans."""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time

import pytest

from afsmc_pin.cli import main
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import DEFAULT_CONFIG
from afsmc_pin.experiments.executors import dask_cluster as dask_executor
from afsmc_pin.experiments.executors.dask_cluster import checked_scheduler_address
from afsmc_pin.experiments.executors.executor import (
    MAX_LOCAL_WORKERS,
    ExecutorError,
    Task,
    make_executor,
)
from afsmc_pin.experiments.executors.process_pool import ProcessExecutor
from afsmc_pin.experiments.executors.serial import SerialExecutor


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
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None,
        protocol="tcp",  # an address the CLI can give: checked, then probed for a handshake
        scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
    ) as cluster:  # fmt: skip
        executor = make_executor(1, scheduler=cluster.scheduler_address)
        assert cluster.scheduler_address in executor.description
        with executor:
            assert sorted(executor.run([Task(square, (i,)) for i in range(5)])) == [
                (i, i * i) for i in range(5)
            ]
        assert cluster.status.name == "running"


def test_no_more_local_workers_start_than_there_are_tasks():
    executor = make_executor(6, tasks=2)
    assert executor.workers == 2 and executor.description == "2 local processes"
    with ProcessExecutor(6) as pool:
        assert sorted(pool.run([Task(square, (i,)) for i in range(3)])) == [(0, 0), (1, 1), (2, 4)]
        assert pool._pool is not None and pool._pool._max_workers == 3
    with pytest.raises(ConfigError, match=f"at most {MAX_LOCAL_WORKERS} "):
        make_executor(MAX_LOCAL_WORKERS + 1)


# ---------------------------------------------------------------------- scheduler addresses
@pytest.mark.parametrize(
    ("address", "message"),
    [
        ("tcp://host:notaport", "the port is not a number 1-65535"),
        ("tcp://host:0", "the port is not a number 1-65535"),
        ("tcp://host:70000", "the port is not a number 1-65535"),
        ("foo://host:1", "unknown scheme 'foo' (allowed: tcp, tls)"),
        ("host:8786", "is not an address"),
        ("tcp://:8786", "is not host:port"),
        ("tcp://host:8786/path", "is not host:port"),
    ],
)
def test_a_malformed_scheduler_address_is_refused_before_connecting(address, message):
    with pytest.raises(ConfigError, match=re.escape(message)):
        checked_scheduler_address(address)


def test_a_scheduler_address_gets_dasks_default_port_and_keeps_ipv6_brackets():
    assert str(checked_scheduler_address("tcp://10.0.0.2")) == "tcp://10.0.0.2:8786"
    assert str(checked_scheduler_address("tcp://[::1]:9000")) == "tcp://[::1]:9000"


class FakeServer:
    """A local TCP server that is not a dask scheduler: it accepts and then ``behaviour``."""

    def __init__(self, behaviour: str) -> None:
        self.socket = socket.create_server(("127.0.0.1", 0))
        self.behaviour = behaviour
        self.connections: list[socket.socket] = []
        self.address = f"tcp://127.0.0.1:{self.socket.getsockname()[1]}"
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self) -> None:
        while True:
            try:
                connection, _ = self.socket.accept()
            except OSError:
                return
            self.connections.append(connection)  # kept open: "silent" never answers
            if self.behaviour == "http":
                connection.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n")
            elif self.behaviour == "closes":
                connection.close()

    def close(self) -> None:
        self.socket.close()
        for connection in self.connections:
            connection.close()


@pytest.mark.parametrize(
    ("behaviour", "message"),
    [
        ("silent", "accepted the connection but sent no dask handshake within 0.3 s"),
        ("http", "answers HTTP: it is a web server, not a dask scheduler"),
        ("closes", "closed the connection without a dask handshake"),
    ],
)
def test_a_port_that_is_not_a_dask_scheduler_is_a_one_line_error(
    behaviour, message, tmp_path, capsys, monkeypatch
):
    pytest.importorskip("distributed")
    monkeypatch.setattr(dask_executor, "HANDSHAKE_TIMEOUT", 0.3)
    server = FakeServer(behaviour)
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(f"base: {DEFAULT_CONFIG}\noverrides: {{simulation.duration: 0.01}}\n")
    try:
        argv = ["sweep", str(sweep), "--scheduler", server.address, "--out", str(tmp_path / "o")]
        assert main([*argv, "--quiet"]) == 2
    finally:
        server.close()
    err = capsys.readouterr().err
    assert err.startswith(f"afsmc-pin: error: the dask scheduler '{server.address}' {message}")
    assert err.count("\n") == 1 and "Traceback" not in err


def test_a_closed_port_is_a_one_line_error():
    with socket.create_server(("127.0.0.1", 0)) as taken:
        port = taken.getsockname()[1]
    with pytest.raises(
        ExecutorError, match="cannot reach the dask scheduler .*: Connection refused"
    ):
        make_executor(1, scheduler=f"tcp://127.0.0.1:{port}")


#: Long enough (6 runs of 30 s) that a warm cache cannot finish the sweep before the Ctrl-C.
CTRL_C_SWEEP = """base: {base}
overrides: {{simulation.duration: 30.0, simulation.step: 1.0e-3, controller.period: 1.0e-3}}
grid: {{seed: [1, 2, 3, 4, 5, 6]}}
"""


def test_ctrl_c_of_a_dask_study_prints_one_line_and_no_worker_traceback(tmp_path):
    pytest.importorskip("distributed")
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(CTRL_C_SWEEP.format(base=DEFAULT_CONFIG))
    command = [sys.executable, "-m", "afsmc_pin.cli", "sweep", str(sweep), "--dask",
               "--workers", "1", "--quiet", "--out", str(tmp_path / "out")]  # fmt: skip
    # Another cluster (or another study) holds dask's default HTTP port: no warning either.
    dashboard = socket.socket()
    try:
        dashboard.bind(("0.0.0.0", 8787))
        dashboard.listen()
    except OSError:
        pass  # already held by someone else: the same situation
    # A terminal's Ctrl-C reaches the whole process group: the command and its workers.
    # As a foreground job: SIGINT at its default (a shell's background job, e.g. a suite
    # started with `&`, hands its children SIGINT ignored, and Python then keeps ignoring it).
    process = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )  # fmt: skip
    try:
        assert "on dask LocalCluster" in process.stdout.readline()
        time.sleep(2.0)  # a run is under way in the worker
        os.killpg(process.pid, signal.SIGINT)
        _, err = process.communicate(timeout=120)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
        dashboard.close()
    assert process.returncode == 130, err
    assert err.strip().splitlines() == ["afsmc-pin: interrupted"], err
