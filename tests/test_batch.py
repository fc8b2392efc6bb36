"""The job backends of `testbed sweep` and `testbed task record` (testbed/batch): every job
once, a job that raises reported with its error, a job past its timeout killed, a worker
killed mid-job (from outside, as a crash or an operator would) retried once on another, and a
Ray address where no Ray head answers refused at once. Small jobs, no scene: the scheduling is
what is tested here; tests/test_sweep.py runs scenes."""

from __future__ import annotations

import os
import signal
import socket
import sys
import threading
import time
from pathlib import Path

import pytest

from testbed.batch.backends import make_pool
from testbed.batch.local import ProcessPool, SerialPool
from testbed.batch.scheduler import run_jobs
from testbed.errors import BadInput

# ----------------------------------------------------------------------------- jobs (module level: they travel by name)


def square(k: int) -> int:
    return k * k


def fails_at_three(k: int) -> int:
    if k == 3:
        raise ValueError("three is not allowed")
    return k


def hangs_at_two(job: tuple[str, int]) -> int:
    """Job 2 writes its pid and sleeps far past any timeout here."""
    folder, k = job
    if k == 2:
        Path(folder, "hang.pid").write_text(str(os.getpid()))
        time.sleep(300)
    return k


def waits_to_be_killed(job: tuple[str, int]) -> tuple[int, int]:
    """The first try of job 1 writes its pid and waits (for the test to kill its worker); a
    second try finds the pid on file and finishes. Returns (k, pid)."""
    folder, k = job
    marker = Path(folder, f"job{k}.pid")
    if k == 1 and not marker.exists():
        marker.write_text(str(os.getpid()))
        time.sleep(120)
        return -1, os.getpid()  # never killed: the test fails on this value
    return k, os.getpid()


def dies_every_time(k: int) -> int:
    if k == 0:
        os.kill(os.getpid(), signal.SIGKILL)
    return k


@pytest.fixture
def ray_pool(local_ray):
    """A pool on the session's local Ray (2 CPUs); this module's jobs travel by value (Ray's
    workers do not have the tests folder on their path)."""
    from ray import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    yield lambda: make_pool("ray")
    cloudpickle.unregister_pickle_by_value(sys.modules[__name__])


def _pool(request, backend: str, timeout: float | None = None):
    """A fresh pool of the backend each call (2 workers, as CI has cores)."""
    if backend == "ray":
        return request.getfixturevalue("ray_pool")()
    return SerialPool(timeout) if backend == "serial" else ProcessPool(2)


def _kill_when_written(path: Path, timeout: float = 90) -> threading.Thread:
    """Kill (SIGKILL) the process whose pid appears in `path`, from another thread."""
    def watch():
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if path.exists() and path.read_text().strip():
                time.sleep(0.5)  # mid-job
                os.kill(int(path.read_text()), signal.SIGKILL)
                return
            time.sleep(0.1)
    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    return thread


# ----------------------------------------------------------------------------- tests


@pytest.mark.parametrize("backend", ["serial", "processes", "ray"])
def test_every_job_runs_once_and_a_job_that_raises_is_reported(request, backend):
    outcomes = list(run_jobs(_pool(request, backend), fails_at_three, range(6)))
    assert sorted(o.job for o in outcomes) == list(range(6))
    assert {o.job: o.value for o in outcomes if o.ok} == {0: 0, 1: 1, 2: 2, 4: 4, 5: 5}
    (bad,) = [o for o in outcomes if not o.ok]
    assert bad.job == 3 and "ValueError: three is not allowed" in bad.error and bad.attempts == 1
    assert sorted(o.value for o in run_jobs(_pool(request, backend), square, range(5))) == [0, 1, 4, 9, 16]


@pytest.mark.parametrize("backend", ["serial", "processes", "ray"])
def test_a_job_past_its_timeout_is_killed_and_reported_and_the_rest_finish(request, backend, tmp_path):
    started = time.monotonic()
    outcomes = {o.job[1]: o for o in run_jobs(_pool(request, backend, 4.0), hangs_at_two, [(str(tmp_path), k) for k in range(4)],
                                                timeout=4.0)}
    assert time.monotonic() - started < 150  # the 300 s sleep did not run out
    assert sorted(outcomes) == [0, 1, 2, 3]
    assert [outcomes[k].value for k in (0, 1, 3)] == [0, 1, 3]
    assert not outcomes[2].ok and "timed out" in outcomes[2].error
    if backend != "serial":  # its worker process was killed (serial interrupts the job instead)
        pid = int((tmp_path / "hang.pid").read_text())
        for _ in range(100):
            if not _alive(pid):
                break
            time.sleep(0.1)
        assert not _alive(pid)


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split()[2] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.parametrize("backend", ["processes", "ray"])
def test_a_worker_killed_mid_job_has_its_job_retried_once_on_another(request, backend, tmp_path):
    killer = _kill_when_written(tmp_path / "job1.pid")
    outcomes = {o.job[1]: o for o in run_jobs(_pool(request, backend), waits_to_be_killed, [(str(tmp_path), k) for k in range(4)])}
    killer.join(1)
    assert sorted(outcomes) == [0, 1, 2, 3] and all(o.ok for o in outcomes.values())
    killed = int((tmp_path / "job1.pid").read_text())
    value, pid = outcomes[1].value
    assert value == 1 and outcomes[1].attempts == 2 and pid != killed
    assert all(outcomes[k].attempts == 1 and outcomes[k].value[0] == k for k in (0, 2, 3))


def test_a_job_whose_worker_dies_on_every_try_is_reported_after_two():
    outcomes = {o.job: o for o in run_jobs(ProcessPool(2), dies_every_time, range(3))}
    assert [outcomes[k].value for k in (1, 2)] == [1, 2]
    assert not outcomes[0].ok and outcomes[0].attempts == 2
    assert "died on each of 2 tries" in outcomes[0].error and "signal 9" in outcomes[0].error


def test_bad_backend_arguments_name_the_argument():
    """The library names its parameter; the command line says it as its flag (`for_flags`)."""
    flags = {"backend": "--backend", "address": "--ray-address", "workers": "--jobs"}
    for args, parameter in ((("gpu",), "backend"), (("serial", None, None, "127.0.0.1:6379"), "address"),
                            (("processes", -1), "workers")):
        with pytest.raises(BadInput) as err:
            make_pool(*args)
        assert err.value.source == parameter
        assert err.value.for_flags(flags).source == flags[parameter]
    with pytest.raises(BadInput) as err:
        make_pool("serial", None, None, "127.0.0.1:6379")
    said = err.value.for_flags(flags).message
    assert said.startswith("--ray-address: ") and "expected --backend ray with it, got --backend serial" in said


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_ray_address_where_no_ray_head_answers_is_refused_at_once(local_ray):
    from testbed.batch.ray_pool import check_address

    started = time.monotonic()
    with pytest.raises(BadInput) as err:
        check_address(f"127.0.0.1:{_closed_port()}")
    assert err.value.source == "address" and "nothing answers" in err.value.message
    # something listens, but it is not a Ray head: it answers a greeting as HTTP/1 would
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen(1)

        def answer():
            conn, _ = server.accept()
            with conn:
                conn.recv(64)
                conn.sendall(b"HTTP/1.1 400 Bad Request\r\n\r\n")
        threading.Thread(target=answer, daemon=True).start()
        with pytest.raises(BadInput) as err:
            check_address(f"127.0.0.1:{server.getsockname()[1]}")
    assert "not a Ray head" in err.value.message
    for bad in ("nowhere", "ray://127.0.0.1:10001", "127.0.0.1:0", "127.0.0.1:http"):
        with pytest.raises(BadInput):
            check_address(bad)
    assert time.monotonic() - started < 30  # refused, not retried for minutes
    # the session's own Ray head passes the same check
    gcs = local_ray.get_runtime_context().gcs_address
    check_address(gcs)


def test_the_backends_load_no_scene_and_no_ray_until_asked():
    code = ("import sys, importlib, pkgutil, testbed.batch as b\n"
            "[importlib.import_module('testbed.batch.' + m.name) for m in pkgutil.iter_modules(b.__path__)]\n"
            "print(sorted(m for m in ('torch', 'pybullet', 'viser', 'ray', 'cv2', 'testbed.sim', 'testbed.app',"
            " 'testbed.sweep') if m in sys.modules))")
    import subprocess

    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.split("\n")[-2] == "[]", out.stdout + out.stderr


def _import_slow_module(folder: str) -> str:
    """Import a module (written for the test) whose import takes 1 s, then sleep on."""
    import importlib

    sys.path.insert(0, folder)
    try:
        importlib.import_module("slow_to_import_for_the_test")
    finally:
        sys.path.remove(folder)
    time.sleep(30)
    return "not timed out"


def test_a_serial_timeout_waits_for_the_import_it_lands_in(tmp_path):
    """An alarm raised inside an import can cross a C++ extension's own imports (torch's,
    through pybind11) and abort the whole process (a sweep's serial job timed out while
    importing torch, exit -6): the timeout lands once the import is done."""
    (tmp_path / "slow_to_import_for_the_test.py").write_text(
        "import time\ntime.sleep(1.0)\nimport sys\nsys.modules[__name__].finished = True\n")
    pool = SerialPool(0.3)
    pool.submit(1, _import_slow_module, str(tmp_path))
    (event,) = pool.wait(0)
    assert event.kind == "timeout"
    module = sys.modules.pop("slow_to_import_for_the_test", None)
    assert module is not None and getattr(module, "finished", False)
