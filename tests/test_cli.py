"""The command line answers at once: `testbed --help` and a verb that builds no scene import
neither torch, nor PyBullet, nor viser; every verb module is listed, with its own help."""

from __future__ import annotations

import argparse
import json
import pkgutil
import subprocess
import sys

import testbed.cli as cli

HEAVY = ("torch", "pybullet", "viser", "cvxpy")


def loaded_after(code: str) -> dict:
    out = subprocess.run([sys.executable, "-c", code + f"\nimport sys, json; print(json.dumps("
                                                       f"{{m: m in sys.modules for m in {HEAVY!r}}}))"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_every_verb_module_is_listed_with_its_own_help():
    modules = {m.name for m in pkgutil.iter_modules(cli.__path__) if not m.name.startswith("_")}
    assert set(cli.VERBS) == modules
    parser = cli.build_parser("*")
    actions = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    helps = {c.dest: c.help for c in actions._choices_actions}
    assert helps == cli.VERBS


def test_help_and_light_verbs_import_no_heavy_library():
    assert not any(loaded_after("from testbed.cli import main\ntry:\n    main(['--help'])\n"
                                "except SystemExit:\n    pass").values())
    assert not any(loaded_after("from testbed.cli import main\ntry:\n    main(['task', 'new', '--help'])\n"
                                "except SystemExit:\n    pass").values())
    assert not any(loaded_after("from testbed.cli import main\nmain(['hbkn', 'replay', '--sequence', 'Tch,Gr'])")
                   .values())


def test_library_errors_name_parameters_and_the_command_line_says_its_flags():
    """A library names its own parameter (`workers`); the command line maps each parameter to
    its flag in one place: the verb's arguments (`dest` -> `--flag`) and the aliases it sets
    where the two differ (`workers` -> `--jobs`), also inside a message (`` `force` ``)."""
    from testbed.errors import BadInput, Problem

    err = BadInput("workers", Problem("", "a whole number of at least 1 (or `backend` serial)", "-1"))
    said = err.for_flags({"workers": "--jobs", "backend": "--backend"})
    assert said.message == "--jobs: expected a whole number of at least 1 (or --backend serial), got -1"
    assert err.for_flags({}) is err and err.for_flags({"seeds": "--seeds"}) is err
    assert BadInput("tasks/x.yaml", "a mapping").for_flags({"x": "--x"}).source == "tasks/x.yaml"
    parser = cli.build_parser("task")
    args = parser.parse_args(["task", "record", "cube_stacking"])
    flags = cli.flags(parser, args)
    assert {k: flags[k] for k in ("workers", "address", "backend", "final", "force", "name_or_path")} == {
        "workers": "--jobs", "address": "--ray-address", "backend": "--backend", "final": "--out",
        "force": "--force", "name_or_path": "PATH"}
    parser = cli.build_parser("sweep")
    flags = cli.flags(parser, parser.parse_args(["sweep", "x.yaml"]))
    assert (flags["perception_noise"], flags["files"], flags["workers"]) == ("--perception-noise", "FILE", "--jobs")


def test_a_parameter_s_error_reads_as_its_flag(capsys, tmp_path):
    assert cli.main(["task", "validate", "cube_stacking", "--physical", "--demonstration", "nope"]) == 2
    err = capsys.readouterr().err
    assert "--demonstration: expected a demonstration of the task" in err and "nope" in err
    (tmp_path / "a_file").write_text("")
    assert cli.main(["task", "new", "fresh", "--dir", str(tmp_path / "a_file")]) == 2
    assert "--dir: expected a folder" in capsys.readouterr().err
