#!/usr/bin/python3
"""Shows on a real case that the baseline gate can fail (ctest verification.baseline_gate_can_fail).

    /usr/bin/python3 verification/harness/gate_selftest.py --case poiseuille --lbde PATH --reports DIR
                                                           --work DIR

Copies the case's committed gate-mode baseline, makes it stricter than the solver for every error
whose better side is below and that is not round-off (each baseline value moved down by ten
tolerances: for poiseuille's BGK errors 1 %) and looser for the last such error (moved up by ten
tolerances),
runs the case in gate mode against that copy and checks that:
    the case fails (exit 1) although every threshold passes;
    it prints one WORSE line per tightened figure (name, baseline, now, tolerance), and nothing else
    worse, changed or missing (the committed baseline itself holds);
    it prints a BETTER line for the loosened figure, which says the baseline can be tightened.
Exit 0 iff all of these hold. The committed baseline is not touched.
"""
import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import baseline as bl  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="poiseuille")
    ap.add_argument("--lbde", required=True)
    ap.add_argument("--reports", required=True)
    ap.add_argument("--work", required=True)
    args = ap.parse_args(argv)
    case_py = HERE.parent / args.case / "case.py"
    committed = HERE.parent / args.case / "baseline.json"
    data = bl.load(committed)
    figs = data.get("modes", {}).get("gate", {}).get("figures")
    if not figs:
        print(f"gate_selftest: FAIL: no committed gate baseline in {committed}")
        return 1
    def width(f):
        return max(f["rel"] * abs(f["value"]), f["abs"])

    # figures with a better side below, far enough from zero to be made stricter (not round-off)
    cands = [n for n, f in figs.items()
             if f["sense"] in ("lower", "small") and f["value"] - 10.0 * width(f) > 0.0]
    if len(cands) < 2:
        print(f"gate_selftest: FAIL: {args.case} has fewer than two errors to tighten and loosen")
        return 1
    strict, loose = cands[:-1], cands[-1]
    for n in strict:                      # ten tolerances better than what the solver gives
        figs[n]["value"] -= 10.0 * width(figs[n])
    figs[loose]["value"] += 10.0 * width(figs[loose])
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    tmp = work / "stricter_baseline.json"
    tmp.write_text(bl.dumps(data))
    cmd = [sys.executable, str(case_py), "--lbde", args.lbde, "--reports", args.reports,
           "--mode", "gate", "--work", str(work / "run"), "--baseline", str(tmp)]
    r = subprocess.run(cmd, env=dict(os.environ, MPLBACKEND="Agg"), capture_output=True, text=True)
    out = r.stdout
    sys.stdout.write(out)
    sys.stderr.write(r.stderr)
    tag = f"[{args.case}] "
    lines = [x[len(tag):] for x in out.splitlines() if x.startswith(tag)]
    problems = []
    if r.returncode != 1:
        problems.append(f"exit status {r.returncode}, expected 1 (the gate must fail)")
    if any(x.startswith("FAIL  ") for x in lines):
        problems.append("a threshold failed: the gate must fail on the baseline alone")
    worse = {x.split(": baseline ")[0][len("WORSE  "):] for x in lines if x.startswith("WORSE  ")}
    if worse != set(strict):
        problems.append(f"WORSE lines for {sorted(worse)}, expected exactly {sorted(strict)}")
    if any(x.startswith(("CHANGED  ", "MISSING  ")) for x in lines):
        problems.append("figures changed or missing against the committed baseline")
    if not any(x.startswith(f"BETTER  {loose}: ") and "can be tightened" in x for x in lines):
        problems.append(f"no BETTER line for {loose}")
    for p in problems:
        print(f"gate_selftest: FAIL: {p}")
    if problems:
        return 1
    print(f"gate_selftest: PASS: a baseline stricter than the solver fails {args.case} "
          f"({len(strict)} WORSE lines), a looser one says it can be tightened")
    return 0


if __name__ == "__main__":
    sys.exit(main())
