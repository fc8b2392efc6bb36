"""`testbed hbkn`: the HBKN intention-reading model without a scene.

Sub-verbs (each prints a human summary, or exactly one JSON object with --json):

    testbed hbkn replay --sequence "Tch,Gr,Th,HI(Th)"
        replay human actions on a fresh HBKN (Fig. 3(a)); print utilities, TPs, CBKL, status
    testbed hbkn recognize --templates T.npz --queries Q.npz [--normalise auto] [--window auto]
        DTW arm-behaviour recognition of each query against the templates (npz or .ts files);
        the normalisation and the Sakoe-Chiba window are learned by leave-one-out over the
        templates unless given
    testbed hbkn scenario FILE [--store DIR]
        play a bear scenario (tasks/bear_play/scenarios/) in the real scene: the simulated
        human performs the behaviours and feedback, the bear perceives, learns and acts; exit 0
        when every expectation held, 1 when one did not, 2 for a bad file

A sub-verb is one `_add_<name>(subparsers)` function registering its parser and handler;
add the function to `SUBVERBS` to add a sub-verb.
"""

from __future__ import annotations

import argparse
import json
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from testbed.errors import EXIT_OK, BadInput, Problem
from testbed.hbkn.constants import BEHAVIOURS
from testbed.hbkn.dtw import BACKENDS, parse_window
from testbed.hbkn.normalisation import NORMALISATIONS, parse_normalisation
from testbed.hbkn.reading import LearningSession, parse_sequence
from testbed.hbkn.recognizer import DTWRecognizer, Template
from testbed.hbkn.tsfile import read_ts


def register(subparsers) -> None:
    parser = subparsers.add_parser("hbkn", help="HBKN intention reading: replay actions, recognise behaviours")
    sub = parser.add_subparsers(dest="hbkn_verb", metavar="SUBVERB")
    sub.required = True
    for add in SUBVERBS:
        add(sub)


def _emit(args: argparse.Namespace, document: dict, lines: list[str]) -> None:
    if args.json:
        print(json.dumps(document))
    else:
        print("\n".join(lines))


# --------------------------------------------------------------------------------------------
# replay
# --------------------------------------------------------------------------------------------
def _add_replay(sub) -> None:
    p = sub.add_parser("replay", help="replay human actions on a fresh HBKN (no scene)")
    p.add_argument(
        "--sequence",
        required=True,
        help='comma-separated human actions: behaviours (Pu), Pos(B), Neg(B), HI(B); e.g. "Tch,Gr,Th,HI(Th)"',
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_replay)


def _replay(args: argparse.Namespace) -> int:
    actions = parse_sequence(args.sequence, source="--sequence")
    session = LearningSession()
    for i, action in enumerate(actions):
        if session.done:
            raise BadInput(
                "--sequence",
                Problem(f"[{i}]", f"no action after HI({session.intent}) at [{i - 1}], which ended the reading", str(action)),
            )
        session.perceive(action)
    net = session.hbkn
    status = session.status
    document = {
        "behaviours": list(BEHAVIOURS),
        "utility": [float(u) for u in net.utility],
        "transition_probability": net.edges(),
        "cbkl": list(session.cbkl),
        "status": status.kind.value,
        "intent": status.intent,
        "intent_confirmed": status.confirmed,
        "trial_behaviours": list(status.trials),
        "steps": [step.to_dict() for step in session.steps],
    }
    lines = [f"replayed {len(actions)} action(s): {', '.join(str(a) for a in actions)}"]
    for step in session.steps:
        lines.append(f"  {step.action!s:10s} -> {step.status}   CBKL [{', '.join(step.cbkl)}]")
    lines.append("utility    " + "  ".join(f"{b}={u:.2f}" for b, u in zip(BEHAVIOURS, net.utility)))
    lines.append("transitions " + "; ".join(f"{a}->{b} {p:.2f}" for a, row in net.edges().items() for b, p in row.items()))
    lines.append(f"CBKL       [{', '.join(session.cbkl)}]")
    lines.append(f"status     {status}")
    _emit(args, document, lines)
    return EXIT_OK


# --------------------------------------------------------------------------------------------
# recognize
# --------------------------------------------------------------------------------------------
def _add_recognize(sub) -> None:
    p = sub.add_parser("recognize", help="recognise arm behaviours by DTW against templates")
    p.add_argument("--templates", required=True, type=Path,
                   help="npz with X (trajectories) and y (labels), or a UCR/UEA .ts file with class labels")
    p.add_argument("--queries", required=True, type=Path,
                   help="npz with X (trajectories) and, for accuracy, y; or a .ts file")
    p.add_argument("--backend", choices=BACKENDS, default="auto", help="DTW implementation (default: auto)")
    p.add_argument("--normalise", default="auto", metavar="NAME",
                   help=f"auto (learned by leave-one-out over the templates) or one of {', '.join(NORMALISATIONS)}")
    p.add_argument("--window", default="auto", metavar="PERCENT",
                   help="Sakoe-Chiba window: auto (learned, 0 to 20 %%), a percentage of the template length "
                        "from 0 to 100, or full (unconstrained)")
    p.add_argument("--no-normalise", action="store_true", help="the same as --normalise none")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_recognize)


def load_trajectories(path: Path, need_labels: bool) -> tuple[list[np.ndarray], list[str] | None, list[str]]:
    """X and y from an npz; `BadInput` naming the file and key for anything wrong.

    A `.ts` file (the UCR/UEA archives' format) is read by `testbed.hbkn.tsfile.read_ts`.
    In an npz, X is either a numeric array n x length x dims, or a 1-D object array of (length x dims)
    arrays when the trajectories differ in length. numpy can store such a ragged object array
    only by pickling it, and unpickling runs code from the file; so every key is read with
    allow_pickle=False, and only X, only when it is an object array inside a real .npz
    archive, is re-read with allow_pickle=True (the notes say so; use files you trust).
    """
    notes: list[str] = []
    if path.suffix.lower() == ".ts":
        xs, ts_labels = read_ts(path)
        if need_labels and ts_labels is None:
            raise BadInput(path, Problem("@classLabel", "true, with a label after every case (the templates need labels)", "false"))
        return xs, ts_labels, notes
    data = _read_npz(path)
    problems: list[Problem] = []
    if "X" not in data:
        problems.append(Problem("X", "an array of trajectories (missing)", f"keys {sorted(data)}"))
    if need_labels and "y" not in data:
        problems.append(Problem("y", "an array of labels, one per trajectory (missing)", f"keys {sorted(data)}"))
    if problems:
        raise BadInput(path, problems)
    X = data["X"]
    if X is None:
        X = _read_key(path, "X", allow_pickle=True)
        notes.append(f"{path}: X is an object array (trajectories of differing lengths); read with allow_pickle=True")
    xs = _split_trajectories(path, X)
    labels = None
    if "y" in data:
        y = data["y"]
        if y is None:
            raise BadInput(path, Problem("y", "an array of strings or integers (not pickled objects)"))
        if y.ndim != 1 or len(y) != len(xs):
            raise BadInput(path, Problem("y", f"a 1-D array of {len(xs)} labels (one per trajectory in X)", f"shape {y.shape}"))
        labels = [str(v) for v in y.tolist()]
    return xs, labels, notes


def _read_npz(path: Path) -> dict[str, np.ndarray | None]:
    """Every array of the archive read without pickle; None for a key holding an object array."""
    if not path.is_file():
        raise BadInput(path, Problem("", "an existing .npz file", "no such file"))
    if not zipfile.is_zipfile(path):
        raise BadInput(path, Problem("", "an .npz archive written by numpy.savez", "not a zip archive"))
    try:
        with np.load(path, allow_pickle=False) as npz:
            keys = list(npz.files)
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as err:
        raise BadInput(path, Problem("", "an .npz archive written by numpy.savez", str(err) or type(err).__name__)) from None
    return {key: _read_key(path, key, allow_pickle=False) for key in keys}


def _read_key(path: Path, key: str, allow_pickle: bool) -> np.ndarray | None:
    try:
        with np.load(path, allow_pickle=allow_pickle) as npz:
            return npz[key]
    except ValueError as err:
        if not allow_pickle and "allow_pickle" in str(err):
            return None  # an object array; the caller decides whether it may be unpickled
        raise BadInput(path, Problem(key, "an array numpy can read", str(err))) from None
    except Exception as err:  # a damaged member, or a pickle that does not load
        raise BadInput(path, Problem(key, "an array numpy can read", f"{type(err).__name__}: {err}")) from None


def _split_trajectories(path: Path, X: np.ndarray) -> list[np.ndarray]:
    if X.dtype == object:
        if X.ndim != 1 or len(X) == 0:
            raise BadInput(path, Problem("X", "a 1-D object array of trajectories (length x dims each)", f"shape {X.shape}"))
        out = []
        for i, item in enumerate(X):
            arr = np.asarray(item)
            if arr.ndim == 1:
                arr = arr[:, None]
            if arr.ndim != 2 or arr.shape[0] < 1 or not np.issubdtype(arr.dtype, np.number):
                raise BadInput(path, Problem(f"X[{i}]", "a numeric array length x dims", f"{arr.dtype} array of shape {arr.shape}"))
            out.append(arr.astype(np.float64))
    else:
        if not np.issubdtype(X.dtype, np.number) or X.ndim != 3 or min(X.shape) < 1:
            raise BadInput(
                path,
                Problem("X", "a numeric array n x length x dims (or an object array of trajectories)", f"{X.dtype} array of shape {X.shape}"),
            )
        out = [np.asarray(x, dtype=np.float64) for x in X]
    for i, arr in enumerate(out):
        if np.isinf(arr).any() or np.isnan(arr).any(axis=1).all():
            raise BadInput(path, Problem(f"X[{i}]", "finite numbers, with NaN only for dropped-out samples", "inf or all NaN"))
    return out


def _recognize(args: argparse.Namespace) -> int:
    normalise = parse_normalisation(args.normalise, "--normalise")
    if args.no_normalise:
        if args.normalise not in ("auto", "none"):
            raise BadInput("--no-normalise", Problem("", "no --normalise other than none beside it", f"--normalise {args.normalise}"))
        normalise = "none"
    window = parse_window(args.window, "--window")
    t_x, t_y, notes = load_trajectories(args.templates, need_labels=True)
    q_x, q_y, q_notes = load_trajectories(args.queries, need_labels=False)
    notes += q_notes
    dims = {x.shape[1] for x in t_x} | {x.shape[1] for x in q_x}
    if len(dims) != 1:
        raise BadInput(args.queries, Problem("X", f"trajectories with the templates' dims ({t_x[0].shape[1]})", f"dims {sorted(dims)}"))
    recognizer = DTWRecognizer([Template(l, x) for x, l in zip(t_x, t_y)], backend=args.backend,
                               normalise=normalise, window=window)
    results = [recognizer.recognise(x, source=f"{args.queries} X[{i}]") for i, x in enumerate(q_x)]
    predicted = [r.label for r in results]
    accuracy = None
    if q_y is not None:
        accuracy = float(np.mean([p == t for p, t in zip(predicted, q_y)]))
    selection = recognizer.selection
    document = {
        "predicted": predicted,
        "distance": [r.distance for r in results],
        "accuracy": accuracy,
        "labels": q_y,
        "backend": recognizer.backend,
        "templates": len(t_x),
        "normalise": recognizer.normalisation,
        "window_percent": recognizer.window_percent,
        "window_radius": recognizer.radius,
        "selection": None if selection is None else selection.to_dict(),
        "notes": notes,
    }
    lines = [f"{len(q_x)} queries against {len(t_x)} templates (DTW backend {recognizer.backend})"]
    lines += [f"  note: {n}" for n in notes]
    lines += _choice_lines(recognizer)
    for i, r in enumerate(results):
        truth = f"  (true {q_y[i]})" if q_y is not None else ""
        lines.append(f"  [{i}] {r.label}  FDTW {r.distance:.4f}{truth}")
    if accuracy is not None:
        lines.append(f"accuracy {accuracy:.3f}")
    _emit(args, document, lines)
    return EXIT_OK


def _choice_lines(recognizer: DTWRecognizer) -> list[str]:
    """What the recogniser compares with, and, when it learned it, each candidate's best."""
    window = "full (unconstrained)" if recognizer.window_percent is None else \
        f"{recognizer.window_percent:g} % (radius {recognizer.radius} samples)"
    selection = recognizer.selection
    if selection is None:
        return [f"normalise {recognizer.normalisation}, window {window}: as given"]
    how = "as given" if not selection.learned else f"{' and '.join(selection.learned)} learned: {selection.reason}"
    lines = [f"normalise {recognizer.normalisation}, window {window}: {how}"]
    if selection.loo_accuracy is not None:
        lines.append(f"  leave-one-out accuracy {selection.loo_accuracy:.3f}; best per normalisation:")
        for name in NORMALISATIONS:
            mine = [c for c in selection.candidates if c.normalise == name]
            if mine:
                top = max(mine, key=lambda c: c.correct)
                span = "full" if top.window_percent is None else f"{top.window_percent:g} %"
                lines.append(f"    {name:12s} {top.accuracy:.3f} at window {span}")
    return lines


# --------------------------------------------------------------------------------------------
# scenario
# --------------------------------------------------------------------------------------------
def _add_scenario(sub) -> None:
    p = sub.add_parser("scenario", help="play a bear scenario in the scene (attention, DTW, HBKN, the bear acting)")
    p.add_argument("file", type=Path, help="a bear scenario, e.g. tasks/bear_play/scenarios/experiment2_ball.yaml")
    p.add_argument("--store", type=Path, default=None,
                   help="folder of learned HBKNs to load and save (default: a fresh temporary one); "
                        "the scenario's `learned` entries fill in what it lacks")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_scenario)


def _scenario(args: argparse.Namespace) -> int:
    from testbed.app.bear_scenario_runner import run_bear_scenario
    from testbed.errors import EXIT_CHECK_FAILED
    from testbed.hbkn.bear_scenario import load_bear_scenario

    scenario = load_bear_scenario(args.file)
    if args.store is not None and args.store.exists() and not args.store.is_dir():
        raise BadInput("--store", Problem("", "a folder (created if missing)", f"{args.store} is a file"))
    results = run_bear_scenario(scenario, store=args.store)
    ok = all(r.ok for r in results)
    document = {"scenario": scenario.name, "file": scenario.path, "participant": scenario.participant,
                "seed": scenario.seed, "ok": ok, "trials": [r.to_dict() for r in results]}
    lines = [f"scenario {scenario.name} (participant {scenario.participant}, seed {scenario.seed})"]
    for r in results:
        d = r.to_dict()
        lines.append(f"  {r.name}: objects {', '.join(r.objects)}; human {', '.join(r.steps)}")
        lines.append(f"    recognised   {', '.join(d['recognised']) or '-'}")
        lines.append("    bear         " + (", ".join(
            f"{a['behaviour']}{' ' + a['object'] if a['object'] else ''} ({a['kind']})" for a in r.bear) or "-"))
        lines.append(f"    inferred     {r.intention or '-'} the {r.object or '-'}"
                     f"{' (confirmed by HI)' if r.confirmed else ''}; status {r.status}")
        moved = ", ".join(f"{o} {m:.2f} m" for o, m in r.displaced.items())
        lines.append(f"    moved        {moved}")
        for m in r.mismatches:
            lines.append(f"    MISMATCH     {m}")
    lines.append("all expectations met" if ok else "some expectations were not met")
    _emit(args, document, lines)
    return EXIT_OK if ok else EXIT_CHECK_FAILED


SUBVERBS: list[Callable] = [_add_replay, _add_recognize, _add_scenario]
