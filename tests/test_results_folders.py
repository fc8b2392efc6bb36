"""Results folders: rows tied to the code that made them, and one writer per folder.

A sweep's row names the digest of the code that made it (`code`) beside that of its files; a
sweep resumed on rows of other code is refused, saying how many rows it would have reused,
unless `force` (which runs them again); rows of this code are reused. A folder is written by
one process at a time: a second sweep on a held folder is refused naming the holder's pid, a
lock left by a dead process is taken over with a notice, and the lock is gone once the sweep
ends, by returning or by an exception. `testbed evaluate` and `task record` hold their lock and
check the code of what they keep the same way. Every job here is a trivial function on the
serial pool (no scene), so the whole file runs in seconds.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from testbed.batch import folder_lock
from testbed.batch.code_digest import PACKAGE, code_digest, digest_of
from testbed.batch.local import SerialPool
from testbed.errors import BadInput
from testbed.sweep.grid import SweepJob
from testbed.sweep.runner import sweep

JOBS = [SweepJob("s.yaml", "irl", 0.0, seed, "d1") for seed in range(3)]


def trivial(job: SweepJob) -> dict:
    """A job's row without a scene: it passes, and says it was run (the row of a real job has more)."""
    return {"file": job.file, "method": job.method, "noise": job.noise, "seed": job.seed, "digest": job.digest,
            "passed": True, "error": None, "first_failure": None, "lag_s": [0.1], "run": {"fresh": True}}


def run(out: Path, **kwargs):
    return sweep(JOBS, out, SerialPool, fn=trivial, **kwargs)


def rows_on_file(out: Path) -> list[dict]:
    return [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]


def restamp(out: Path, code: str | None) -> None:
    """The rows on file as if another version of the code (None: one from before rows named it) made them."""
    rows = rows_on_file(out)
    for row in rows:
        row["run"]["fresh"] = False
        row.pop("code")
        if code is not None:
            row["code"] = code
    (out / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))


# ----------------------------------------------------------------------------- the code digest


def test_the_code_digest_is_of_every_file_of_the_package(tmp_path):
    digest = code_digest()
    assert len(digest) == 16 and int(digest, 16) >= 0 and code_digest() == digest
    package = tmp_path / "pkg"
    (package / "perception" / "weights").mkdir(parents=True)
    (package / "a.py").write_text("x = 1\n")
    (package / "perception" / "weights" / "w.pt").write_bytes(b"\0\1")
    (package / "__pycache__").mkdir()
    (package / "__pycache__" / "a.cpython-311.pyc").write_bytes(b"compiled")
    first = digest_of(package)
    (package / "__pycache__" / "a.cpython-311.pyc").write_bytes(b"compiled again")
    assert digest_of(package) == first  # bytecode is not the code
    (package / "perception" / "weights" / "w.pt").write_bytes(b"\0\2")
    assert digest_of(package) != first  # the weights make rows too
    (package / "perception" / "weights" / "w.pt").write_bytes(b"\0\1")
    (package / "a.py").write_text("x = 2\n")
    assert digest_of(package) != first
    started = time.perf_counter()
    assert digest_of(PACKAGE) == digest  # the package itself, hashed afresh: well under a second
    assert time.perf_counter() - started < 1.0


# ----------------------------------------------------------------------------- rows tied to their code


def test_every_row_a_sweep_writes_names_its_code(tmp_path):
    result = run(tmp_path)
    assert result.ran == 3
    assert [r["code"] for r in rows_on_file(tmp_path)] == [code_digest()] * 3
    assert all(r["code"] == code_digest() for r in result.rows)


def test_rows_of_this_code_are_reused(tmp_path):
    run(tmp_path)
    restamp(tmp_path, code_digest())
    again = run(tmp_path)
    assert (again.ran, again.kept) == (0, 3)
    assert [r["run"]["fresh"] for r in rows_on_file(tmp_path)] == [False] * 3


@pytest.mark.parametrize("code", ["0123456789abcdef", None], ids=["other code", "no code"])
def test_a_resume_on_rows_of_other_code_is_refused_and_force_runs_them_again(tmp_path, code):
    run(tmp_path)
    restamp(tmp_path, code)
    rows = rows_on_file(tmp_path)
    with pytest.raises(BadInput) as err:
        run(tmp_path)
    message = err.value.message
    assert str(tmp_path / "results.jsonl") in message and "reused 3 row(s)" in message
    assert "`force`" in message and "`out`" in message
    assert (code or "no code digest") in message
    assert rows_on_file(tmp_path) == rows  # nothing run, nothing written
    forced = run(tmp_path, force=True)
    assert (forced.ran, forced.kept) == (3, 0)
    assert [(r["code"], r["run"]["fresh"]) for r in rows_on_file(tmp_path)] == [(code_digest(), True)] * 3


def test_a_resume_counts_only_the_rows_it_would_reuse(tmp_path):
    run(tmp_path)
    rows = rows_on_file(tmp_path)
    rows[0]["code"] = rows[1]["code"] = "0123456789abcdef"
    rows[1]["error"] = "timed out"  # run again with retry_errors: not reused
    (tmp_path / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    with pytest.raises(BadInput) as err:
        run(tmp_path, retry_errors=True)
    assert "reused 1 row(s)" in err.value.message


def test_the_command_line_says_force_and_out(tmp_path):
    run(tmp_path)
    restamp(tmp_path, "0123456789abcdef")
    with pytest.raises(BadInput) as err:
        run(tmp_path)
    said = err.value.for_flags({"force": "--force", "out": "--out"}).message
    assert "pass --force" in said and "another --out" in said


# ----------------------------------------------------------------------------- one writer per folder


HOLD = """
import sys, time
from pathlib import Path
from testbed.batch.folder_lock import hold
with hold(Path(sys.argv[1]), command="the first sweep"):
    print("held", flush=True)
    time.sleep(120)
"""


@pytest.fixture
def holder():
    """Hold a lock in another process, until the test ends."""
    started = []

    def start(lock: Path) -> subprocess.Popen:
        proc = subprocess.Popen([sys.executable, "-c", HOLD, str(lock)], stdout=subprocess.PIPE, text=True)
        started.append(proc)
        assert proc.stdout.readline().strip() == "held"
        return proc

    yield start
    for proc in started:
        proc.kill()
        proc.wait(timeout=30)


def test_a_second_sweep_on_a_held_folder_is_refused_naming_the_holder(tmp_path, holder):
    proc = holder(tmp_path / ".lock")
    with pytest.raises(BadInput) as err:
        run(tmp_path)
    message = err.value.message
    assert f"process {proc.pid}" in message and socket.gethostname() in message and "the first sweep" in message
    assert str(tmp_path / ".lock") in message
    assert not (tmp_path / "results.jsonl").exists()  # refused before any job ran
    assert folder_lock.read_holder(tmp_path / ".lock").pid == proc.pid  # and the holder's lock left alone


def test_through_the_command_line_it_exits_2(tmp_path, holder):
    proc = holder(tmp_path / ".lock")
    scenario = Path(__file__).with_name("sweep_scenarios") / "place_blue.yaml"
    out = subprocess.run([sys.executable, "-m", "testbed.cli", "sweep", str(scenario), "--backend", "serial",
                          "--out", str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 2 and f"process {proc.pid}" in out.stderr, out.stderr
    assert "--out" in out.stderr


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait(timeout=30)
    return proc.pid


def test_a_lock_left_by_a_dead_process_is_taken_over_with_a_notice(tmp_path, capsys):
    dead = _dead_pid()
    stale = folder_lock.Holder(dead, socket.gethostname(), "2020-01-01T00:00:00", "a sweep that was killed")
    (tmp_path / ".lock").write_text(json.dumps(stale.__dict__))
    result = run(tmp_path)
    assert result.ran == 3
    err = capsys.readouterr().err
    assert f"took over the lock of process {dead}, which is no longer running" in err
    assert not (tmp_path / ".lock").exists()


def test_a_lock_of_another_host_is_refused_saying_how_to_remove_it(tmp_path):
    other = folder_lock.Holder(1, "elsewhere.example", "2020-01-01T00:00:00", "testbed sweep x.yaml")
    (tmp_path / ".lock").write_text(json.dumps(other.__dict__))
    with pytest.raises(BadInput) as err:
        run(tmp_path)
    assert "elsewhere.example" in err.value.message and f"remove {tmp_path / '.lock'}" in err.value.message
    assert (tmp_path / ".lock").exists()


def test_the_lock_is_held_while_the_sweep_runs_and_released_after(tmp_path):
    seen = []
    sweep(JOBS, tmp_path, SerialPool, fn=trivial,
          progress=lambda *counts: seen.append(folder_lock.read_holder(tmp_path / ".lock")))
    assert seen and all(h is not None and h.pid == os.getpid() for h in seen)
    assert not (tmp_path / ".lock").exists()


def test_the_lock_is_released_after_an_exception_and_an_interrupt(tmp_path):
    def interrupt(done, failed, errors, total):
        if done:
            assert folder_lock.read_holder(tmp_path / ".lock").pid == os.getpid()  # held until now
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep(JOBS, tmp_path, SerialPool, fn=trivial, progress=interrupt)
    assert not (tmp_path / ".lock").exists() and len(rows_on_file(tmp_path)) == 1
    restamp(tmp_path, "0123456789abcdef")
    with pytest.raises(BadInput):  # refused: rows of other code
        run(tmp_path)
    assert not (tmp_path / ".lock").exists()
    assert run(tmp_path, force=True).ran == 3  # and the folder is free


def test_the_lock_removes_only_its_own_file(tmp_path):
    lock = tmp_path / ".lock"
    with folder_lock.hold(lock, command="me") as me:
        assert folder_lock.read_holder(lock) == me
        successor = folder_lock.Holder(me.pid + 1, me.host, me.started, "someone else")
        lock.write_text(json.dumps(successor.__dict__))
    assert folder_lock.read_holder(lock) == successor


# ----------------------------------------------------------------------------- evaluate and record


def _eval_job():
    from testbed.evaluate.jobs import EvalJob

    return EvalJob("irl", "p1", "no/such/task.yaml", "m", "d", 0.0, "suite", -1, 2, 0)


def test_evaluate_holds_its_folder(tmp_path, holder):
    from testbed.evaluate.runner import evaluate

    proc = holder(tmp_path / ".lock")

    def no_pool():
        raise AssertionError("no job may run on a held folder")

    with pytest.raises(BadInput) as err:
        evaluate([_eval_job()], tmp_path, no_pool)
    assert f"process {proc.pid}" in err.value.message and not (tmp_path / "rows.jsonl").exists()


def test_evaluate_keeps_only_lines_of_this_code(tmp_path):
    from testbed.evaluate.runner import ROWS, evaluate

    job = _eval_job()
    (tmp_path / ROWS).write_text(json.dumps({"job": job.head(), "rows": [], "code": "0123456789abcdef"}) + "\n")
    with pytest.raises(BadInput) as err:
        evaluate([job], tmp_path, SerialPool)
    assert str(tmp_path / ROWS) in err.value.message and "reused 1 job(s)" in err.value.message
    assert not (tmp_path / ".lock").exists()
    (tmp_path / ROWS).write_text(json.dumps({"job": job.head(), "rows": [], "code": code_digest()}) + "\n")
    kept = evaluate([job], tmp_path, SerialPool)
    assert (kept.ran, kept.kept) == (0, 1)
    forced = evaluate([job], tmp_path, SerialPool, force=True)  # run again: its task file is missing, so it fails
    assert forced.ran == 1 and len(forced.failed) == 1


def _trial_job(trial: int = 0):
    from testbed.authoring.record import TrialJob

    return TrialJob("no/such/task.yaml", "demo", trial, trial, ("a",), 5.0, (), "scene")


def _trial_line(trial: int, code: str | None) -> dict:
    line = {"trial": trial, "seed": trial, "rate_hz": 5.0, "scene": "scene", "actions": ["a"], "readings": []}
    return line if code is None else {**line, "code": code}


def test_record_holds_its_partial_file(tmp_path, holder):
    from testbed.authoring.record import lock_path, record

    final = tmp_path / "demo.jsonl.gz"
    assert lock_path(final) == tmp_path / "demo.partial.jsonl.lock"
    proc = holder(lock_path(final))

    def no_pool():
        raise AssertionError("no trial may run on a held recording")

    with pytest.raises(BadInput) as err:
        record([_trial_job()], final, no_pool)
    assert f"process {proc.pid}" in err.value.message and not (tmp_path / "demo.partial.jsonl").exists()


@pytest.mark.parametrize("code", ["0123456789abcdef", None], ids=["other code", "no code"])
def test_record_keeps_only_trials_of_this_code(tmp_path, code):
    from testbed.authoring.record import lock_path, partial_path, read_lines, record

    final = tmp_path / "demo.jsonl.gz"
    partial = partial_path(final)
    partial.write_text(json.dumps(_trial_line(0, code)) + "\n")
    with pytest.raises(BadInput) as err:
        record([_trial_job()], final)
    assert str(final) in err.value.message and "kept 1 trial(s)" in err.value.message
    assert "`force`" in err.value.message and not final.exists()
    assert not lock_path(final).exists()
    partial.write_text(json.dumps(_trial_line(0, code_digest())) + "\n")
    kept = record([_trial_job()], final)
    assert (kept.kept, kept.recorded) == (1, 0) and read_lines(final) == [_trial_line(0, code_digest())]
    assert not lock_path(final).exists()


def test_a_finished_recording_of_other_code_is_up_to_date(tmp_path):
    """The shipped recordings name no code: a finished recording whose trials match the scene
    stays up to date (the code check is for a resumed partial file, not every edit)."""
    from testbed.authoring.record import record, write_final

    final = tmp_path / "demo.jsonl.gz"
    write_final(final, [_trial_line(0, None)])

    def no_pool():
        raise AssertionError("an up-to-date recording records nothing")

    kept = record([_trial_job()], final, no_pool)
    assert (kept.kept, kept.recorded) == (1, 0)
