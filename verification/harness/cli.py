"""Command line shared by every case:

    /usr/bin/python3 verification/<case>/case.py --lbde PATH --reports DIR [--mode gate|full] [--work DIR]
                                                 [--extended] [--update-baseline] [--baseline FILE]

--extended (or LBDE_EXTENDED=1, set by `ci/report --full`) adds to full mode the runs too long for
the default report (e.g. the finest resolution of a sweep); a case without such runs ignores it.

Case.main (case.py) parses these arguments, runs the case's body and applies its baseline: the
figures are compared with the case's committed baseline for the mode (baseline.py; the case's
Policy holds its regression tolerances and the file, by default baseline.json beside case.py; a
case without a baseline file is not compared and says so).

--update-baseline (or LBDE_UPDATE_BASELINES=1) writes the run's figures as the mode's baseline and
prints what changed, only if every threshold passes; --baseline FILE compares with (or updates)
another file than the case's (tests of the gate).
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path

from . import baseline as bl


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
