"""`testbed sweep`: scenarios over seeds and perception noise, in the real scene.

A small sweep (a short scenario, two seeds, two noise levels) on a local Ray with 2 CPUs gives
the same rows as the serial backend, also when one of Ray's workers is killed mid-scene (its
job is retried); an interrupted sweep resumed with the same folder runs only the jobs without
a row; a job past --job-timeout is reported; bad arguments exit 2 at once, an unreachable Ray
address included. The parts without a scene (seed ranges, noise lists, the Wilson interval,
the table, the plot, which jobs a resume runs) are checked on their own. A recording is the
same byte for byte on Ray as in one process.
"""

from __future__ import annotations

import gzip
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from testbed.batch.backends import make_pool
from testbed.batch.local import SerialPool
from testbed.cli import main
from testbed.errors import BadInput
from testbed.report import charts
from testbed.sweep import plot
from testbed.sweep.grid import SweepJob, parse_noise, parse_seeds, plan
from testbed.sweep.job import deterministic
from testbed.sweep.results import read_rows, to_run
from testbed.sweep.runner import sweep
from testbed.sweep.summary import Cell, summarise, table, wilson

SHORT = Path(__file__).with_name("sweep_scenarios") / "place_blue.yaml"
SEEDS, NOISES = (0, 1), (0.0, 0.3)


def cli(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "testbed.cli", "sweep", *map(str, args)], capture_output=True,
                          text=True, timeout=timeout)


# ----------------------------------------------------------------------------- without a scene


def test_seed_ranges_and_noise_lists():
    assert parse_seeds("0-4") == (0, 1, 2, 3, 4)
    assert parse_seeds("3") == (3,)
    assert parse_seeds("0-2,10, 1") == (0, 1, 2, 10)
    assert parse_noise("0,0.05,0.1,0.2") == (0.0, 0.05, 0.1, 0.2)
    for text in ("5-2", "-3", "a-b", "1-", "", "0-2,,3"):
        with pytest.raises(BadInput) as err:
            parse_seeds(text)
        assert err.value.source == "seeds"  # the library names its parameter; the command line, --seeds
    assert "low to high" in str(pytest.raises(BadInput, parse_seeds, "5-2").value)
    for text in ("-0.1", "1.5", "nan", "x", "0,,0.1"):
        with pytest.raises(BadInput) as err:
            parse_noise(text)
        assert err.value.source == "perception_noise"


def test_the_wilson_interval():
    low, high = wilson(20, 20)
    assert high == 1.0 and low == pytest.approx(0.8389, abs=1e-3)  # 20 of 20 is not [1, 1]
    low, high = wilson(0, 20)
    assert low == pytest.approx(0.0, abs=1e-12) and high == pytest.approx(0.1611, abs=1e-3)
    low, high = wilson(5, 10)
    assert (low, high) == pytest.approx((0.2366, 0.7634), abs=1e-3)  # symmetric about 0.5
    assert wilson(0, 0) == (0.0, 1.0)


def test_the_jobs_of_a_sweep_are_every_file_seed_and_noise_once_in_order():
    fig10 = Path("tasks/cube_stacking/scenarios/fig10.yaml")
    jobs = plan([SHORT, fig10, SHORT], (2, 0), (0.1, 0.0))
    assert len(jobs) == 8 and jobs == sorted(jobs)
    assert {(j.file, j.noise, j.seed) for j in jobs} >= {("tasks/cube_stacking/scenarios/fig10.yaml", 0.1, 2)}
    assert {j.file for j in jobs} == {"tasks/cube_stacking/scenarios/fig10.yaml", "tests/sweep_scenarios/place_blue.yaml"}
    assert [j.seed for j in plan([fig10], None, (0.0,))] == [3]  # the file's own seed
    with pytest.raises(BadInput) as err:  # a bear scenario is not an intention scenario
        plan([Path("tasks/bear_play/scenarios/experiment1_ball.yaml")], None, (0.0,))
    assert "experiment1_ball.yaml" in err.value.message


def test_a_resume_runs_only_the_jobs_without_a_row(tmp_path):
    jobs = [SweepJob("s.yaml", "irl", n, s, "d1") for n in (0.0, 0.1) for s in range(3)]
    rows = {j.key: {"file": j.file, "method": j.method, "noise": j.noise, "seed": j.seed, "digest": "d1",
                    "error": "timed out" if j.seed == 2 else None} for j in jobs if j.noise == 0.0}
    assert [j.key for j in to_run(jobs, rows, tmp_path)] == [j.key for j in jobs if j.noise == 0.1]
    assert len(to_run(jobs, rows, tmp_path, retry_errors=True)) == 4  # and the error row
    assert len(to_run(jobs, rows, tmp_path, force=True)) == 6
    rows[jobs[0].key]["digest"] = "d0"  # a row made from another version of the files
    with pytest.raises(BadInput) as err:
        to_run(jobs, rows, tmp_path)
    assert "`force`" in err.value.message  # its parameter; the command line says --force
    assert "pass --force" in err.value.for_flags({"force": "--force", "out": "--out"}).message
    # a damaged last line (an interrupt while it was written) is dropped
    path = tmp_path / "results.jsonl"
    path.write_text(json.dumps(rows[jobs[1].key]) + "\n" + '{"file": "s.yaml", "meth')
    assert list(read_rows(path)) == [jobs[1].key]


def _row(file, noise, seed, passed, failure=None):
    return {"file": file, "method": "irl", "noise": noise, "seed": seed, "passed": passed, "error": None,
            "first_failure": failure, "lag_s": [0.1, 0.3], "run": {"latency_ms": [40.0, 60.0]}}


def test_the_summary_table_and_the_plot():
    miss = {"step": 2, "expected": "remove red", "suggested": "place green", "message": ""}
    rows = [_row("tasks/cube_stacking/scenarios/fig10.yaml", 0.0, s, True) for s in range(4)]
    rows += [_row("tasks/cube_stacking/scenarios/fig10.yaml", 0.2, s, s < 1, None if s < 1 else miss)
             for s in range(4)]
    rows += [{**_row("other.yaml", 0.2, 0, None), "error": "timed out"}, _row("other.yaml", 0.2, 1, True)]
    cells = summarise(rows)
    assert [(c.scenario, c.noise, c.runs, c.passed, c.errors) for c in cells] == [
        ("cube_stacking/fig10", 0.0, 4, 4, 0), ("cube_stacking/fig10", 0.2, 4, 1, 0), ("other", 0.2, 1, 1, 1)]
    assert cells[1].rate == 0.25 and (cells[1].low, cells[1].high) == pytest.approx(wilson(1, 4))
    assert cells[1].first_failure == "step 2: suggested 'place green', not 'remove red' (3 of 3)"
    assert cells[0].latency_ms == 50.0 and cells[0].lag_s == pytest.approx(0.2)
    # the right suggestion without the warning the step expected says so, not "X, not X"
    quiet = {"step": 2, "expected": "grasp spoon", "suggested": "grasp spoon", "correction": False,
             "expected_correction": True, "message": "expected a correction"}
    [cell] = summarise([_row("other.yaml", 0.1, 0, False, quiet)])
    assert cell.first_failure == "step 2: 'grasp spoon' shown without the correction expected (1 of 1)"
    lines = table(cells)
    assert len(lines) == 4 and " 25.0 %" in lines[2] and "[" in lines[2]
    # the plot: each point in its scenario's colour where its rate is
    img = plot.draw(cells)
    assert img.shape == (charts.HEIGHT, charts.WIDTH, 3)
    blue, orange = np.array(charts.COLOURS[0]), np.array(charts.COLOURS[1])
    assert _colour_near(img, blue, _point(cells, 1)) and _colour_near(img, orange, _point(cells, 2))
    assert not _colour_near(img, blue, _point(cells, 0, rate=0.2))  # below its interval: nothing drawn


def _point(cells: list[Cell], k: int, rate: float | None = None) -> tuple[int, int]:
    """Where plot.draw puts cell k (its axes: the noise levels of all cells, rate 0 to 1)."""
    noises = sorted({c.noise for c in cells})
    span = (noises[-1] - noises[0]) or 0.1
    lo, hi = noises[0] - 0.06 * span, noises[-1] + 0.06 * span
    x0, x1, y0, y1 = charts.LEFT, charts.WIDTH - charts.RIGHT, charts.HEIGHT - charts.BOTTOM, charts.TOP
    c = cells[k]
    return (round(x0 + (c.noise - lo) / (hi - lo) * (x1 - x0)), round(y0 + (c.rate if rate is None else rate) * (y1 - y0)))


def _colour_near(img, colour, at, radius: int = 6) -> bool:
    x, y = at
    patch = img[y - radius:y + radius + 1, x - radius:x + radius + 1].reshape(-1, 3).astype(int)
    return bool((np.abs(patch - colour).sum(axis=1) < 40).any())


def test_bad_arguments_exit_2_naming_the_argument(capsys):
    for args, fragment in (((SHORT, "--seeds", "5-2"), "--seeds"),
                           ((SHORT, "--perception-noise", "-0.1"), "--perception-noise"),
                           ((SHORT, "--jobs", "0"), "--jobs"),
                           ((SHORT, "--job-timeout", "0"), "--job-timeout"),
                           ((SHORT, "--backend", "serial", "--ray-address", "127.0.0.1:6379"), "--ray-address"),
                           ((Path("nope.yaml"),), "nope.yaml")):
        assert main(["sweep", *map(str, args)]) == 2
        assert fragment in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_:  # argparse: an unknown backend
        main(["sweep", str(SHORT), "--backend", "gpu"])
    assert exit_.value.code == 2 and "--backend" in capsys.readouterr().err


def test_an_unreachable_ray_address_exits_2_at_once(tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    for verb in (("sweep", SHORT, "--out", tmp_path), ("task", "record", "cube_stacking", "--backend", "ray",
                                                         "--out", tmp_path)):
        out = subprocess.run([sys.executable, "-m", "testbed.cli", *map(str, verb), "--ray-address",
                              f"127.0.0.1:{port}"], capture_output=True, text=True, timeout=120)
        assert out.returncode == 2, out.stderr
        assert "--ray-address" in out.stderr and "nothing answers" in out.stderr and "Traceback" not in out.stderr
    assert not (tmp_path / "results.jsonl").exists()


def test_the_verb_answers_at_once_without_heavy_libraries():
    code = ("import sys\nfrom testbed.cli import main\ntry:\n    main(['sweep', '--help'])\nexcept SystemExit:\n"
            "    pass\nprint(sorted(m for m in ('torch', 'pybullet', 'viser', 'ray', 'cv2') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip().splitlines()[-1] == "[]", out.stdout + out.stderr


# ----------------------------------------------------------------------------- in the scene


@pytest.fixture(scope="module")
def serial_rows(tmp_path_factory) -> list[dict]:
    """The small sweep on the serial backend: 2 seeds x 2 noise levels of the short scenario."""
    out = tmp_path_factory.mktemp("serial")
    result = sweep(plan([SHORT], SEEDS, NOISES), out, lambda: SerialPool())
    assert result.ran == 4 and result.errors == 0
    return result.rows


def test_the_serial_sweep_has_a_row_per_job_with_what_the_issue_asks(serial_rows):
    assert [(r["noise"], r["seed"]) for r in serial_rows] == [(n, s) for n in NOISES for s in SEEDS]
    for row in serial_rows:
        assert row["scenario"] == "place_blue" and row["task"] == "cube_stacking" and row["error"] is None
        assert isinstance(row["passed"], bool) and row["steps"] == 2
        assert len(row["lag_s"]) == 2 and len(row["run"]["latency_ms"]) == 2 and row["run"]["wall_s"] > 0
        assert row["frames"] > 20
        assert (row["first_failure"] is None) == row["passed"]
    assert all(r["corrupted"] == 0 for r in serial_rows if r["noise"] == 0.0)
    assert all(r["corrupted"] > 0 for r in serial_rows if r["noise"] == 0.3)  # 30 % of 20+ frames
    assert all(r["passed"] for r in serial_rows if r["noise"] == 0.0)


def _parent(pid: int) -> int:
    with open(f"/proc/{pid}/stat") as f:
        return int(f.read().rsplit(")", 1)[1].split()[1])


def _descends_from_this_process(pid: int) -> bool:
    try:
        while pid > 1:
            pid = _parent(pid)
            if pid == os.getpid():
                return True
    except (OSError, ValueError, IndexError):
        pass
    return False


def _ray_worker_running_a_job() -> int | None:
    """A worker of this test's Ray (a descendant of this process: its raylet's child) busy
    with a job (Ray names the process after the task's function)."""
    for entry in Path("/proc").iterdir():
        try:
            if entry.name.isdigit() and (entry / "cmdline").read_bytes().startswith(b"ray::call") \
                    and _descends_from_this_process(int(entry.name)):
                return int(entry.name)
        except OSError:
            continue
    return None


def test_ray_gives_the_serial_rows_and_a_worker_killed_mid_scene_is_retried(serial_rows, local_ray, tmp_path):
    killed = []

    def kill_one():
        end = time.monotonic() + 300
        while time.monotonic() < end and not killed:
            pid = _ray_worker_running_a_job()
            if pid is not None:
                time.sleep(2.0)  # well into its scene
                try:
                    os.kill(pid, signal.SIGKILL)
                    killed.append(pid)
                except ProcessLookupError:
                    continue
            time.sleep(0.2)

    killer = threading.Thread(target=kill_one, daemon=True)
    killer.start()
    result = sweep(plan([SHORT], SEEDS, NOISES), tmp_path, lambda: make_pool("ray"))
    killer.join(5)
    assert killed, "no Ray worker was seen running a job"
    assert result.ran == 4 and result.errors == 0 and result.retried >= 1
    assert [deterministic(r) for r in result.rows] == [deterministic(r) for r in serial_rows]
    assert any(r["run"]["attempts"] == 2 for r in result.rows)
    rows = [json.loads(line) for line in (tmp_path / "results.jsonl").read_text().splitlines()]
    assert [deterministic(r) for r in rows] == [deterministic(r) for r in serial_rows]  # the file, sorted
    assert (tmp_path / "pass_rate.png").stat().st_size > 1000
    assert json.loads((tmp_path / "summary.json").read_text())[0]["runs"] == 2


def test_with_an_address_the_sweep_joins_a_running_cluster(serial_rows, local_ray, tmp_path):
    """The command line joins the session's Ray (a cluster of one machine, as `ray start
    --head` makes one) rather than starting a Ray of its own."""
    gcs = local_ray.get_runtime_context().gcs_address
    out = cli(SHORT, "--seeds", "1", "--ray-address", gcs, "--out", tmp_path, "--json")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["backend"] == "ray" and doc["ran"] == 1
    assert doc["cluster"] == {"address": gcs, "nodes": 1, "cpus": 2, "local": False}
    (row,) = map(json.loads, (tmp_path / "results.jsonl").read_text().splitlines())
    assert deterministic(row) == next(deterministic(r) for r in serial_rows if (r["seed"], r["noise"]) == (1, 0.0))


def _interruptible() -> None:
    """In the child: Ctrl-C's default. A test run started in the background (`make test &`)
    ignores SIGINT, children inherit that, and Python then installs no KeyboardInterrupt."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_an_interrupted_sweep_resumed_runs_only_the_jobs_without_a_row(serial_rows, tmp_path):
    args = [SHORT, "--seeds", "0-2", "--backend", "serial", "--out", tmp_path]
    first = subprocess.Popen([sys.executable, "-m", "testbed.cli", "sweep", *map(str, args)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=_interruptible)
    results = tmp_path / "results.jsonl"
    end = time.monotonic() + 300
    while time.monotonic() < end and not (results.exists() and results.read_text().count("\n") >= 1):
        time.sleep(0.2)
    first.send_signal(signal.SIGINT)
    _, err = first.communicate(timeout=120)
    assert first.returncode == 130, err
    before = {(r["seed"], r["noise"]): r for r in map(json.loads, results.read_text().splitlines())}
    assert 1 <= len(before) < 3
    out = cli(*args, "--json")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert (doc["kept"], doc["ran"]) == (len(before), 3 - len(before))
    after = [json.loads(line) for line in results.read_text().splitlines()]
    assert [r["seed"] for r in after] == [0, 1, 2]
    for row in after:  # a finished job was not run again: its measured wall time is the first run's
        if (row["seed"], row["noise"]) in before:
            assert row["run"] == before[row["seed"], row["noise"]]["run"]
    same = {(r["seed"], r["noise"]): deterministic(r) for r in serial_rows}
    assert [deterministic(r) for r in after[:2]] == [same[0, 0.0], same[1, 0.0]]  # as the serial sweep's rows
    assert doc["summary"][0]["runs"] == 3


def test_a_job_past_the_timeout_is_reported_with_exit_1(tmp_path):
    out = cli(SHORT, "--backend", "serial", "--job-timeout", "0.5", "--out", tmp_path, "--json")
    assert out.returncode == 1, out.stderr
    doc = json.loads(out.stdout)
    assert doc["errors"] == 1 and doc["summary"][0]["errors"] == 1 and doc["summary"][0]["runs"] == 0
    (row,) = map(json.loads, (tmp_path / "results.jsonl").read_text().splitlines())
    assert row["passed"] is None and "timed out" in row["error"] and "--job-timeout" in row["error"]


def test_a_recording_on_ray_is_the_same_byte_for_byte(local_ray, tmp_path):
    """`testbed task record --backend ray`: the trials of a demonstration (cut to their first
    action, to stay small) recorded on Ray give the file one process gives."""
    import dataclasses

    from testbed.authoring.record import plan_jobs, record
    from testbed.intent.task_model import model_of
    from testbed.tasks.loader import load_task

    task = load_task("cube_stacking")
    model = model_of(task)
    jobs = [dataclasses.replace(j, actions=j.actions[:1]) for j in plan_jobs(task, model, next(iter(model.demonstrations)),
                                                                             2, seed=5)]
    here = record(jobs, tmp_path / "serial" / "demo.jsonl.gz")
    on_ray = record(jobs, tmp_path / "ray" / "demo.jsonl.gz", lambda: make_pool("ray", 2))
    assert here.recorded == on_ray.recorded == 2 and not on_ray.failed
    data = (tmp_path / "ray" / "demo.jsonl.gz").read_bytes()
    assert data == (tmp_path / "serial" / "demo.jsonl.gz").read_bytes()
    lines = [json.loads(line) for line in gzip.decompress(data).decode().splitlines()]
    assert [d["trial"] for d in lines] == [0, 1] and all(len(d["readings"]) > 5 for d in lines)


def test_image_faults_are_axes_of_their_own():
    """`--fault light=0,0.5 --fault sensor=0.5`: each level of each fault is a condition, the
    level 0 of any fault is the one without faults, and each runs at every noise rate; the
    summary has a cell per fault and level, and pools the scenarios per fault for the plot."""
    from testbed.sweep.grid import parse_fault_axes
    from testbed.sweep.summary import ALL, pooled

    assert parse_fault_axes(["light=0,0.5", "sensor=0.5", "light=0.5"]) == ("", "light=0.5", "sensor=0.5")
    assert parse_fault_axes(None) == ("",)
    for bad in ("light", "light=", "dark=0.5", "light=1.5"):
        with pytest.raises(BadInput) as err:
            parse_fault_axes([bad])
        assert "--fault" in err.value.message
    jobs = plan([SHORT], (0, 1), (0.0, 0.1), faults=parse_fault_axes(["light=0,0.5", "sensor=0.5"]))
    assert len(jobs) == 2 * 2 * 3 and [j.key for j in jobs] == sorted(j.key for j in jobs)
    assert {j.fault for j in jobs} == {"", "light=0.5", "sensor=0.5"}
    rows = [{**_row("a.yaml", 0.0, s, True), "fault": f} for f in ("", "light=0.5") for s in range(2)]
    rows += [{**_row("b.yaml", 0.0, s, s == 0), "fault": "light=0.5"} for s in range(2)]
    cells = summarise(rows)
    assert [(c.scenario, c.fault, c.passed, c.runs) for c in cells] == [
        ("a", "", 2, 2), ("a", "light=0.5", 2, 2), ("b", "light=0.5", 1, 2)]
    together = pooled(rows)
    assert [(c.scenario, c.fault_name, c.level, c.passed, c.runs) for c in together] == [
        (ALL, "", 0.0, 2, 2), (ALL, "light", 0.5, 3, 4)]
    assert "light=0.5" in table(cells)[2]
    img = plot.draw_faults(together)
    assert img.shape == (charts.HEIGHT, charts.WIDTH, 3)
    assert main(["sweep", str(SHORT), "--fault", "frames=2"]) == 2


def test_a_fault_reaches_perception_through_a_sweep_job(tmp_path):
    """A job with `frames=0.5` runs its scene with 15 % of its frames dropped and 15 % late:
    the row says how many, and the job without the fault has none."""
    jobs = plan([SHORT], (0,), (0.0,), faults=("", "frames=0.5"))
    result = sweep(jobs, tmp_path, SerialPool)
    clean, faulty = result.rows
    assert (clean["fault"], faulty["fault"]) == ("", "frames=0.5")
    assert clean["frame_faults"] == {} and clean["error"] is None and faulty["error"] is None
    counts = faulty["frame_faults"]
    assert counts["dropped"] > 0 and counts["late"] > 0
    share = (counts["dropped"] + counts["late"]) / faulty["frames"]
    assert 0.15 < share < 0.45  # 0.3 x 0.5 dropped and as many late


def test_the_readme_table_tool_counts_each_scenario_under_each_condition(tmp_path):
    """tools/sweep_table.py: a cell is passed/runs of one scenario under one condition, the
    columns in FAULTS' order, a pooled row, the failures and the code digests listed."""
    def row(file, fault, seed, passed, noise=0.0):
        return {"code": "c0de", "file": file, "seed": seed, "noise": noise, "fault": fault, "passed": passed,
                "error": None, "first_failure": None if passed else {"step": 1, "expected": "a", "suggested": "b"},
                "lag_s": [0.1, 0.3], "digest": "d", "method": "irl"}
    stack, cup = "tasks/cube_stacking/scenarios/fig10.yaml", "tasks/table_setting/scenarios/cup_first.yaml"
    rows = [row(stack, "sensor=0.5", 0, True), row(stack, "sensor=0.5", 1, False), row(stack, "light=0.5", 0, True),
            row(cup, "light=0.5", 0, True), row(cup, "light=0.5", 1, True)]
    (tmp_path / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    done = subprocess.run([sys.executable, "tools/sweep_table.py", str(tmp_path)], capture_output=True, text=True,
                          cwd=Path(__file__).resolve().parents[1], timeout=60)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == "| scenario | light=0.5 | sensor=0.5 |"
    assert "| cube_stacking/fig10 | 1/1 | 1/2 |" in lines
    assert "| table_setting/cup_first | 2/2 | - |" in lines
    assert "| **all** | **3/3** | **1/2** |" in lines
    assert "| mean lag a step, all | 0.20 s | 0.20 s |" in lines
    assert "5 rows, seeds 0-1 (2), code c0de" in done.stdout
    assert f"failed: {stack} seed 1 sensor=0.5 noise 0.0" in done.stdout


def test_the_table_tool_compares_rows_job_by_job_with_another_codes(tmp_path):
    """tools/sweep_table.py --against: rows of the same job are the same but for the code and
    the worker, differ only in a step's lag, or differ otherwise (named with the field)."""
    def row(seed, code, lag=(0.1, 0.3), passed=True, wall=1.0):
        return {"code": code, "file": "tasks/cube_stacking/scenarios/fig10.yaml", "seed": seed, "noise": 0.0,
                "fault": "", "passed": passed, "error": None, "first_failure": None, "lag_s": list(lag),
                "digest": "d", "method": "irl", "run": {"wall_s": wall}}
    new, old = tmp_path / "new", tmp_path / "old"
    for folder, rows in ((new, [row(0, "n3w", wall=2.0), row(1, "n3w", lag=(0.2, 0.3)), row(2, "n3w", passed=False),
                                row(3, "n3w")]),
                         (old, [row(0, "01d"), row(1, "01d"), row(2, "01d")])):
        folder.mkdir()
        (folder / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    done = subprocess.run([sys.executable, "tools/sweep_table.py", str(new), "--against", str(old), "--json"],
                          capture_output=True, text=True, cwd=Path(__file__).resolve().parents[1], timeout=60)
    assert done.returncode == 0, done.stderr
    against = json.loads(done.stdout)["against"]
    assert (against["matched"], against["only_here"], against["same"], against["lags_only"]) == (3, 1, 1, 1)
    assert against["other"] == ["tasks/cube_stacking/scenarios/fig10.yaml seed 2  noise 0.0: passed"]
    assert against["mean_lag_s"] == [0.217, 0.2]
