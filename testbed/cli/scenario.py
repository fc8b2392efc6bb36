"""`testbed scenario run FILE`: a scripted scenario in the real scene, headless, checked.

Intention scenarios (`tasks/<task>/scenarios/*.yaml` with `steps`) run the human's actions
and compare the intention model's suggestion with each step's `expect`; bear scenarios
(`tasks/bear_play/scenarios/*.yaml` with `trials`: `tasks.scenario.scenario_kind`) run the
HBKN experiments (the same runner as `testbed hbkn scenario`). Exit 0: every step passed;
1: a mismatch; 2: a bad file.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from xml.etree import ElementTree as ET

from testbed.cli._common import emit, output_file
from testbed.errors import EXIT_CHECK_FAILED, EXIT_OK, BadInput, Problem


def register(subparsers) -> None:
    parser = subparsers.add_parser("scenario", help="run scripted scenarios in the real scene, headless")
    sub = parser.add_subparsers(dest="scenario_verb", metavar="SUBVERB")
    sub.required = True
    p = sub.add_parser("run", help="perform a scenario's steps and check the suggestions")
    p.add_argument("files", nargs="+", type=Path, metavar="FILE", help="scenario files (YAML)")
    p.add_argument("--predictor", "--method", dest="predictor", default="irl", metavar="PREDICTOR",
                   help="who suggests: irl (default), frequency, markov, bayes, gru, oracle, uniform, "
                        "package.module:Class or path/to/file.py:Class")
    p.add_argument("--perception-noise", type=float, default=0.0, metavar="RATE",
                   help="replace each frame's reading by a wrong one at this rate (seeded by the scenario)")
    p.add_argument("--fault", action="append", default=None, metavar="NAME=LEVEL",
                   help="an image fault at a level from 0 to 1, like light=0.5 (repeat for several: light, "
                        "camera, sensor, occlusion, frames; seeded by the scenario's seed)")
    p.add_argument("--junit", default=None, metavar="FILE.xml", help="also write a JUnit XML report")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from testbed.app.perception_agent import PerceptionAgent
    from testbed.app.scenario_runner import run_scenario
    from testbed.tasks.scenario import load_scenario, scenario_kind

    if not 0.0 <= args.perception_noise <= 1.0:
        raise BadInput("--perception-noise", Problem("", "a rate in [0, 1]", str(args.perception_noise)))
    from testbed.perception.faults import parse_faults

    faults = parse_faults(args.fault)
    junit = output_file(args.junit, "--junit") if args.junit else None
    loaded = []
    for path in args.files:  # validate every file before running any
        if scenario_kind(path) == "bear":
            from testbed.hbkn.bear_scenario import load_bear_scenario
            loaded.append(("bear", load_bear_scenario(path)))
        else:
            loaded.append(("intent", load_scenario(path)))
    perception, documents, suites, lines = None, [], [], []
    for kind, scenario in loaded:
        if kind == "bear":
            doc, suite, text = _run_bear(scenario)
        else:
            perception = perception or PerceptionAgent()
            verbose = not args.json
            result = run_scenario(scenario, args.predictor, args.perception_noise, scenario.seed, perception,
                                  on_step=_printer(scenario) if verbose else None, faults=faults)
            doc, suite = result.to_dict(), result.junit()
            text = [f"{'PASS' if result.passed else 'FAIL'} {scenario.path} ({result.seconds:.0f} s)"]
        documents.append(doc)
        suites.append(suite)
        lines += text
    passed = all(d["passed"] for d in documents)
    if junit is not None:
        root = ET.Element("testsuites")
        root.extend(suites)
        ET.ElementTree(root).write(junit, encoding="unicode", xml_declaration=True)
    document = documents[0] if len(documents) == 1 else {"passed": passed, "scenarios": documents}
    emit(args, document, lines)
    return EXIT_OK if passed else EXIT_CHECK_FAILED


def _printer(scenario):
    print(f"scenario {scenario.name} ({scenario.task.name}, seed {scenario.seed})", file=sys.stderr, flush=True)

    def show(step) -> None:
        what = step.human or (f"robot: {step.robot}" if step.robot else "(start)")
        mark = "ok  " if step.ok else "FAIL"
        corr = " [correction]" if step.correction else ""
        print(f"  {mark} {what:<18} -> suggests {step.suggested!s:<16}{corr}"
              + (f"  ({step.message}; read state {step.state})" if not step.ok else ""), file=sys.stderr, flush=True)
    return show


def _run_bear(scenario) -> tuple[dict, ET.Element, list[str]]:
    from testbed.app.bear_scenario_runner import run_bear_scenario

    results = run_bear_scenario(scenario)
    passed = all(r.ok for r in results)
    doc = {"scenario": scenario.name, "file": scenario.path, "kind": "bear", "passed": passed,
           "trials": [r.to_dict() for r in results]}
    suite = ET.Element("testsuite", name=f"bear scenario {scenario.name}", tests=str(len(results)),
                       failures=str(sum(not r.ok for r in results)))
    for r in results:
        case = ET.SubElement(suite, "testcase", classname=f"scenario.{scenario.name}", name=r.name)
        if not r.ok:
            ET.SubElement(case, "failure", message="; ".join(r.mismatches))
    return doc, suite, [f"{'PASS' if passed else 'FAIL'} {scenario.path}"]
