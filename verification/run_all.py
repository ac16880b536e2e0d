#!/usr/bin/python3
"""Run every verification case (verification/cases.txt) in one mode, then write the report index.

    /usr/bin/python3 verification/run_all.py --lbde PATH --reports DIR [--mode full|gate] [--work DIR]
                                             [--jobs N] [--update-baselines]

The cases are those of verification/cases.txt, the list ctest reads too (one ctest per line).
Exit status is non-zero if any fails.
With --jobs N (default: one per core) N cases run at a time, each solver single-threaded
(LBDE_THREADS=1) unless LBDE_THREADS is set; a case flagged `alone` in cases.txt (the benchmark:
it measures speed) runs afterwards with nothing beside it.
The longest cases start first, so that no core idles at the end while one long case runs on:
the durations of the last run in this mode (DURATIONS in the reports folder), and for cases not
timed yet the flag `long` in cases.txt. Such a case also gets LBDE_CASE_JOBS = --jobs: it runs
that many of its independent solver runs at a time.
Every case compares its figures with its committed baseline for the mode (harness/baseline.py);
--update-baselines makes each passing case write its figures as that baseline instead, printing
what changed (review the diff of verification/*/baseline.json, then commit it).
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from harness import index  # noqa: E402


CASES = HERE / "cases.txt"  # case  label  timeout  [flags]


def case_flags() -> dict:
    """{case: set of flags} of cases.txt, in its order."""
    out = {}
    for line in CASES.read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, _label, _timeout, *flags = line.split()
            out[name] = set(flags)
    return out


def discover() -> list:
    """The case.py of every case of cases.txt."""
    return [HERE / name / "case.py" for name in case_flags()]


DURATIONS = "run_all_durations.json"  # {mode: {case: seconds}} of the last run, in the reports folder


def expected_seconds(case: Path, mode: str, known: dict) -> float:
    name = case.parent.relative_to(HERE).as_posix()
    if name in known.get(mode, {}):
        return known[mode][name]
    return 1e9 if runs_long(case) else 0.0


def runs_long(case: Path) -> bool:
    return "long" in case_flags().get(case.parent.name, ())


def runs_alone(case: Path) -> bool:
    """A case that must not share the machine (it measures speed) is flagged `alone`."""
    return "alone" in case_flags().get(case.parent.name, ())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lbde", default=os.environ.get("LBDE"), help="solver binary (default $LBDE)")
    ap.add_argument("--reports", required=True)
    ap.add_argument("--mode", choices=("gate", "full"), default="full")
    ap.add_argument("--work", help="folder for solver outputs (default: temporary per case)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="cases at a time (default: cores)")
    ap.add_argument("--update-baselines", action="store_true",
                    help="each passing case writes its figures as its committed baseline for the mode")
    args = ap.parse_args(argv)
    if not args.lbde:
        ap.error("--lbde PATH or LBDE is required")
    jobs = max(1, args.jobs)
    env = dict(os.environ, MPLBACKEND="Agg")
    if jobs > 1:
        env.setdefault("LBDE_THREADS", "1")

    def run(case: Path) -> tuple:
        name = case.parent.relative_to(HERE).as_posix()
        cmd = [sys.executable, str(case), "--lbde", args.lbde, "--reports", args.reports,
               "--mode", args.mode]
        if args.work:
            cmd += ["--work", str(Path(args.work) / name)]
        if args.update_baselines:
            cmd.append("--update-baseline")
        t0 = time.time()
        alone = runs_alone(case)
        case_env = dict(os.environ, MPLBACKEND="Agg") if alone else dict(env)
        if runs_long(case):  # it starts first and spreads its independent runs over the cores
            case_env.setdefault("LBDE_CASE_JOBS", str(jobs))
        r = subprocess.run(cmd, env=case_env,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        sys.stdout.write(r.stdout)  # whole, so that parallel cases do not interleave
        took = time.time() - t0
        print(f"run_all: {name}: {'PASS' if r.returncode == 0 else f'FAIL (exit {r.returncode})'} "
              f"in {took:.1f} s", flush=True)
        return name, r.returncode, took

    cases = discover()
    durations_file = Path(args.reports) / DURATIONS
    try:
        known = json.loads(durations_file.read_text())
    except (OSError, ValueError):
        known = {}
    # longest first (a stable sort keeps the folder order among equals)
    shared = sorted((c for c in cases if not runs_alone(c)), key=lambda c: -expected_seconds(c, args.mode, known))
    alone = [c for c in cases if runs_alone(c)]
    t_start = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        results = list(pool.map(run, shared))
    results += [run(c) for c in alone]
    failed = [name for name, rc, _ in results if rc != 0]
    known.setdefault(args.mode, {}).update({name: took for name, _, took in results})
    Path(args.reports).mkdir(parents=True, exist_ok=True)
    durations_file.write_text(json.dumps(known, indent=1, sort_keys=True) + "\n")
    print(f"run_all: {len(results)} cases in {time.time() - t_start:.0f} s ({jobs} at a time)")
    print(index.write_index(args.reports))
    if failed:
        print(f"run_all: {len(failed)} case(s) failed: {', '.join(failed)}")
        return 1
    print("run_all: every case passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
