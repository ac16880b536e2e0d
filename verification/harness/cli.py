"""Command line shared by every case:

    /usr/bin/python3 verification/<case>/case.py --lbde PATH --reports DIR [--mode gate|full] [--work DIR]
                                                 [--extended] [--update-baseline] [--baseline FILE]

--extended (or LBDE_EXTENDED=1, set by `ci/report --full`) adds to full mode the runs too long for
the default report (e.g. the finest resolution of a sweep); a case without such runs ignores it.

`execute(case, title, reference, body, baseline=POLICY)` parses the arguments, calls body(args) ->
(result, pngs, notes), compares the result's figures with the case's committed baseline for the mode
(baseline.py; POLICY holds the case's regression tolerances and the file, by default baseline.json
beside case.py), writes the report, prints one verdict line per threshold and one line per figure
worse or better than its baseline, and returns the exit status: 0 iff every threshold passes and no
figure is worse than its baseline beyond its tolerance (a case without a baseline file is not
compared and says so). A solver failure still writes a failing report.

--update-baseline (or LBDE_UPDATE_BASELINES=1) writes the run's figures as the mode's baseline and
prints what changed, only if every threshold passes; --baseline FILE compares with (or updates)
another file than the case's (tests of the gate).
"""
from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import traceback
from pathlib import Path

from . import baseline as bl
from . import report, runner, thresholds


def parse_args(description: str, argv=None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--lbde", help="solver binary (default: $LBDE)")
    ap.add_argument("--reports", required=True, help="reports root; writes <root>/verification/<case>/")
    ap.add_argument("--mode", choices=("gate", "full"), default="full",
                    help="gate: minimal resolutions that still check every threshold; full: whole sweep")
    ap.add_argument("--work", help="folder for solver outputs (default: a temporary folder, removed)")
    ap.add_argument("--threads", type=int, help="solver threads (default: $LBDE_THREADS or the solver's)")
    ap.add_argument("--extended", action="store_true", default=os.environ.get("LBDE_EXTENDED") == "1",
                    help="full mode plus the longest runs (default: $LBDE_EXTENDED == 1)")
    ap.add_argument("--update-baseline", action="store_true",
                    default=os.environ.get("LBDE_UPDATE_BASELINES") == "1",
                    help="write this run's figures as the mode's committed baseline (only if every "
                         "threshold passes) and print what changed (default: $LBDE_UPDATE_BASELINES == 1)")
    ap.add_argument("--baseline", help="baseline file (default: the case's, baseline.json beside case.py)")
    return ap.parse_args(argv)


def baseline_mode(args) -> str:
    """The baseline section of a run: its mode; "extended" for full mode with --extended (compared
    with the "full" section while it has none of its own: the extra runs' figures are new)."""
    return "extended" if args.mode == "full" and args.extended else args.mode


def apply_baseline(case: str, result: dict, policy, mode: str, path=None, update: bool = False) -> list:
    """Compare result's figures with the baseline (or write it, if update); store the comparison
    in result["baseline"], fail the verdict on a regression; return the lines to print."""
    if policy is None:
        result["baseline"] = {"status": "no policy", "mode": mode, "gating": True, "entries": [],
                              "counts": {}, "regressions": 0, "path": ""}
        return ["baseline: the case declares no baseline policy (not compared)"]
    path = Path(path or policy.path)
    figs = bl.figures_from_result(result, policy)
    out = []
    if update:
        full = bl.load(path).get("modes", {}).get("full", {}).get("figures", {})
        if result["verdict"] == "pass" and mode == "extended" and full and all(
                f["name"] in full and full[f["name"]]["value"] == f["value"] for f in figs) \
                and len(full) == len(figs):
            out.append("baseline extended: the same figures as the full baseline, not written twice")
        elif result["verdict"] == "pass":
            out += bl.update(figs, path, mode, case)
        else:
            out.append(f"baseline NOT updated: the case fails its thresholds ({path})")
    section = mode
    if mode == "extended" and mode not in bl.load(path).get("modes", {}):
        section = "full"
    cmp = bl.compare(figs, path, section, gating=policy.gating)
    cmp["why"] = policy.why
    result["baseline"] = cmp
    if cmp["regressions"]:
        result["verdict"] = "fail"
    return out + bl.lines(cmp)


def execute(case: str, title: str, reference: dict, body, argv=None, doc: str = "",
            baseline=None) -> int:
    args = parse_args(doc.strip().splitlines()[0] if doc else title, argv)
    tmp = None
    if args.work:
        args.work = Path(args.work).resolve()
        args.work.mkdir(parents=True, exist_ok=True)
    else:
        tmp = tempfile.mkdtemp(prefix=f"lbde-{case}-")
        args.work = Path(tmp)
    try:
        args.lbde = runner.lbde_path(args.lbde)
        result, pngs, notes = body(args)
    except Exception as exc:  # a crash or solver failure is a failing case, with a report
        traceback.print_exc()
        fail = thresholds.equal_to("case ran to completion (1 = yes)", 0.0, 1.0)
        result = report.make_result(case, title, reference, {}, [], [fail], [], args.mode)
        pngs, notes = {}, [f"The case did not complete: {type(exc).__name__}: {exc}"]
    finally:
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)
    base_lines = apply_baseline(case, result, baseline, baseline_mode(args), args.baseline,
                                args.update_baseline)
    folder = report.write_report(result, pngs, args.reports, notes)
    for t in result["thresholds"]:
        print(f"[{case}] {thresholds.verdict_line(t)}")
    for line in base_lines:
        print(f"[{case}] {line}")
    print(f"[{case}] verdict {result['verdict'].upper()} -> {folder / 'report.html'}")
    sys.stdout.flush()
    return 0 if result["verdict"] == "pass" else 1
