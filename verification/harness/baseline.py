"""Regression baselines: the committed figures of a case, compared with every run.

A case fails when a figure crosses its threshold (thresholds.py); it also fails when a figure gets
worse than its committed, reviewed baseline by more than that figure's regression tolerance, even
inside the threshold. A figure better than its baseline beyond the tolerance passes and says that the
baseline can be tightened.

Figure: a named number with a sense and a tolerance (a dict, so that any kind of case can make one):
    {"name": str, "value": float, "sense": "lower" | "higher" | "small" | "centre" | "both",
     "ref": float (centre only), "rel": float, "abs": float}
    lower   worse when it grows (errors, residuals, counts of failed runs)
    higher  worse when it falls
    small   worse when |value| grows (row errors and signed deviations that should be zero)
    centre  worse when |value - ref| grows (an observed order checked in [lo, hi]: ref = midpoint;
            a count checked == target: ref = target)
    both    a quantity whose right value the baseline does not know (a drag coefficient, a step
            count): any change beyond the tolerance fails as "changed"
    tolerance width = max(rel * |baseline value|, abs)

The API any case plugs into (verification cases through cli.execute, the benchmark's trend, later
the HET validation with its deterministic quantities per seed):
    gate(figures, path, mode, case, write=False, gating=True) -> (comparison, printable lines)
    compare(figures, path, mode, gating=True)   -> comparison dict (stored as result["baseline"])
    update(figures, path, mode, case)           -> lines saying what changed; writes the file
e.g. figs = [figure("seed 1: eroded mass at 40 s", m, "both", rel=1e-3), ...];
     cmp, out = gate(figs, HERE / "baseline.json", mode, "het", write=args.update_baseline);
     result["baseline"] = cmp (report.py renders it; index.py lists its regressions); fail on
     cmp["regressions"].
Verification cases describe their tolerances with a Policy (next to their thresholds in case.py),
and figures_from_result(result, policy) turns a result dict into figures: every threshold value
and every numeric row figure except timings.

Baseline file (committed, one per case; one figure per line so that a change reads in the diff):
    {"case": ..., "modes": {"gate": {"figures": {NAME: {"value", "sense", ["ref",] "rel", "abs"}}},
                            "full": {...}, ["extended": {...}]}}
(extended = full mode with --extended, `ci/report --full`; compared with "full" until it has its
own section: its extra runs' figures are then "new").
It is written only by an explicit update (`case.py --update-baseline`, `run_all.py
--update-baselines`, `ci/report --update-baselines`), never by a plain run.
"""
from __future__ import annotations

import fnmatch
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

SENSES = ("lower", "higher", "small", "centre", "both")
FAILING = ("worse", "changed", "missing")
# Status order in reports: what fails first, then what can be tightened, then the rest.
STATUS_ORDER = ("worse", "changed", "missing", "better", "new", "same")
# Row keys that are timings or machine-dependent: never figures of a regression baseline.
TIMING_KEYS = ("wall_time_s", "mlups", "*wall*", "*steps_per_s*", "*steps/s*", "*mlups*",
               "*cpu*", "*seconds*")
# A row key holding one of these words is an error or deviation: lower is better.
DEVIATION_WORDS = ("error", "err_", "_err", "rel_err", "dev", "resid", "drift", "minus", "diff",
                   "imbalance", "leak", "mismatch")


@dataclass(frozen=True)
class Tol:
    """A regression tolerance: width = max(rel * |baseline|, abs); sense overrides the default."""

    rel: float = 0.0
    abs: float = 0.0
    sense: str | None = None


SKIP = None  # a rule whose tolerance is SKIP leaves the matching figures out of the baseline


DEFAULT_WHY = ("Default tolerances: the solver is deterministic (the same code gives the same "
               "bits, with 1 or 2 threads), so 0.1 % relative is far above round-off and below any "
               "change of the numerics worth reviewing; a threshold's figure gets at least 1 % of "
               "its limit (10 % of a round-off limit: 1e-11 for an exact case's 1e-10), a row error "
               "or deviation at least 1e-12 (round-off level), a count checked == n none.")


@dataclass
class Policy:
    """The regression tolerances of one case, stated next to its thresholds.

    rel, abs        default tolerance of every figure
    threshold_floor abs floor of a threshold's figure as a fraction of its limit's scale (|limit|
                    for <= and >=, half the width for [lo, hi]); 0 for == (counts: exact)
    exact_floor     the same fraction for a limit at round-off level (<= exact_limit, e.g. 1e-10
                    for an exact case): such a figure is round-off, which may double or triple
                    with a harmless change of the order of operations
    row_floor       abs floor of a row figure as a fraction of the largest |value| of that column
                    in its variant (so that an entry near zero is judged on the column's scale)
    error_abs       abs floor of a row error or deviation (a key holding one of DEVIATION_WORDS:
                    lower is better), round-off level: an exact variant's 1e-14 may become 3e-14
                    without regressing; 1e-12 in the figure's unit (relative, or SI) is far above
                    round-off and far below any physical effect the cases measure
    rules           (glob on the figure name, Tol or SKIP), first match wins; names look like
                    "threshold: NAME" and "VARIANT, N = 16: KEY"
    rows            whether numeric row figures are figures (else thresholds only)
    row_id          row keys that identify a row besides N (e.g. ("lambda", "Ma") of a map), named
                    in the figure's name: "VARIANT, N = 32, lambda = 0.8, Ma = 0.1: KEY"; rows
                    not told apart so get "#2", "#3" in their order
    skip_keys       row keys never taken (timings); globs
    path            the baseline file (default: baseline.json beside case.py)
    gating          False: compared and reported as a trend, never failing (throughput)
    why             one sentence for the report: how these tolerances were chosen
    """

    rel: float = 1e-3
    abs: float = 0.0
    threshold_floor: float = 1e-2
    exact_floor: float = 1e-1
    exact_limit: float = 1e-9
    row_floor: float = 1e-9
    error_abs: float = 1e-12
    rules: list = field(default_factory=list)
    rows: bool = True
    row_id: tuple = ()
    skip_keys: tuple = TIMING_KEYS
    path: Path | None = None
    gating: bool = True
    why: str = DEFAULT_WHY
    extract: object = None  # optional callable(result, policy) -> figures (instead of the default)

    def rule_for(self, name: str):
        for pattern, tol in self.rules:
            if fnmatch.fnmatchcase(name, pattern):
                return True, tol
        return False, None


# ---- figures -----------------------------------------------------------------------------------

def figure(name: str, value, sense: str = "both", rel: float = 1e-3, abs: float = 0.0,
           ref: float | None = None) -> dict:
    """One named figure (see the module doc)."""
    if sense not in SENSES:
        raise ValueError(f"sense {sense!r} not in {SENSES}")
    if sense == "centre" and ref is None:
        raise ValueError("a centre figure needs ref")
    f = {"name": name, "value": _num(value), "sense": sense, "rel": _round3(rel), "abs": _round3(abs)}
    if sense == "centre":
        f["ref"] = float(ref)
    return f


def _round3(x) -> float:
    """A tolerance to 3 significant digits (it reads in the baseline file; no false precision)."""
    return float(f"{float(x):.3g}")


def _num(v):
    if v is None:
        return None
    v = float(v)
    return v


_LIMIT = re.compile(r"^\s*(<=|>=|==)\s*(\S+)\s*$")
_RANGE = re.compile(r"^\s*in \[\s*(\S+),\s*(\S+)\s*\]\s*$")


def threshold_sense(limit: str):
    """(sense, ref, scale) from a threshold's limit text (thresholds.py writes them)."""
    m = _RANGE.match(limit)
    if m:
        lo, hi = float(m.group(1)), float(m.group(2))
        return "centre", 0.5 * (lo + hi), 0.5 * (hi - lo)
    m = _LIMIT.match(limit)
    if m:
        op, x = m.group(1), float(m.group(2))
        if op == "<=":
            return "lower", None, abs(x)
        if op == ">=":
            return "higher", None, abs(x)
        return "centre", x, 0.0
    return "both", None, 0.0


def _is_number(v) -> bool:
    return isinstance(v, (int, float))  # bools too: a flag that flips is a change


def _apply(policy: Policy, name: str, value, sense: str, ref, floor: float):
    """The figure for name with the policy's default or rule tolerance; None if skipped."""
    matched, tol = policy.rule_for(name)
    if matched and tol is SKIP:
        return None
    if matched:
        rel, ab, sense = tol.rel, tol.abs, tol.sense or sense
    else:
        rel, ab = policy.rel, max(policy.abs, floor)
    if sense == "centre" and ref is None:
        sense = "both"
    return figure(name, value, sense, rel, ab, ref)


def variant_label(name: str) -> str:
    """A variant's name without its trailing explanation in parentheses ("(error = ..., N column
    unused)", 20 characters or more), which the report shows once and a figure name need not repeat."""
    if not name.endswith(")"):
        return name
    depth = 0
    for i in range(len(name) - 1, -1, -1):
        depth += {")": 1, "(": -1}.get(name[i], 0)
        if depth == 0:
            short = name[:i].rstrip()
            return short if short and len(name) - i >= 20 else name
    return name


def figures_from_result(result: dict, policy: Policy) -> list:
    """Every threshold value and (policy.rows) every numeric row figure but timings, as figures."""
    if policy.extract is not None:
        return list(policy.extract(result, policy))
    out, seen = [], {}

    def add(f):
        # NaN is not a figure (result.json stores it as null): a figure that turns NaN is missing
        if f is None or f["value"] is None or not math.isfinite(f["value"]):
            return
        k = seen.get(f["name"], 0)
        seen[f["name"]] = k + 1
        if k:
            f["name"] = f"{f['name']} #{k + 1}"
        out.append(f)

    for t in result.get("thresholds", []):
        sense, ref, scale = threshold_sense(str(t.get("limit", "")))
        frac = policy.exact_floor if 0.0 < scale <= policy.exact_limit and sense == "lower" \
            else policy.threshold_floor
        add(_apply(policy, f"threshold: {t['name']}", t.get("value"), sense, ref, frac * scale))
    if not policy.rows:
        return out
    for var in result.get("variants", []):
        rows = var.get("rows", [])
        col_max = {}
        for r in rows:
            for k, v in r.items():
                if _is_number(v) and math.isfinite(float(v)):
                    col_max[k] = max(col_max.get(k, 0.0), abs(float(v)))
        for r in rows:
            for k, v in r.items():
                if k == "N" or not _is_number(v):
                    continue
                if any(fnmatch.fnmatchcase(k.lower(), p) for p in policy.skip_keys):
                    continue
                is_err = any(w in k.lower() for w in DEVIATION_WORDS) or k.lower().startswith("err")
                if k in policy.row_id:
                    continue
                ids = "".join(f", {i} = {r[i]:.6g}" if isinstance(r[i], float) else f", {i} = {r[i]}"
                              for i in policy.row_id if r.get(i) is not None)
                name = f"{variant_label(var['name'])}, N = {r.get('N')}{ids}: {k}"
                floor = policy.row_floor * col_max.get(k, 0.0)
                add(_apply(policy, name, v, "small" if is_err else "both", None,
                           max(floor, policy.error_abs) if is_err else floor))
    return out


# ---- comparison --------------------------------------------------------------------------------

def width(f: dict, base: float) -> float:
    return max(f["rel"] * abs(base), f["abs"])


def judge(f: dict, base: float) -> str:
    """same / worse / better / changed for one figure against its baseline value."""
    now = f["value"]
    if now is None or not math.isfinite(now):
        return "same" if base is None or not math.isfinite(base) else "worse"
    if base is None or not math.isfinite(base):
        return "better"
    w = width(f, base)
    s = f["sense"]
    if s == "lower":
        d = now - base
    elif s == "higher":
        d = base - now
    elif s == "small":
        d = abs(now) - abs(base)
    elif s == "centre":
        d = abs(now - f["ref"]) - abs(base - f["ref"])
    else:
        return "changed" if abs(now - base) > w else "same"
    if d > w:
        return "worse"
    if d < -w:
        return "better"
    return "same"


def load(path) -> dict:
    path = Path(path)
    if not path.is_file():
        return {}
    return json.loads(path.read_text())


REPO = Path(__file__).resolve().parents[2]


def display_path(path) -> str:
    """path relative to the repository when inside it (reports read the same on every machine)."""
    p = Path(path).resolve()
    try:
        return p.relative_to(REPO).as_posix()
    except ValueError:
        return str(p)


def compare(figures: list, path, mode: str, gating: bool = True) -> dict:
    """Compare figures with the baseline file's mode section.

    Returns {"path", "mode", "status": "compared" | "no baseline", "gating", "entries":
    [{"name", "baseline", "now", "tolerance", "sense", "status"}], "counts": {status: n},
    "regressions": n} (regressions = figures worse, changed or missing; 0 when not gating)."""
    path = Path(path)
    section = load(path).get("modes", {}).get(mode)
    out = {"path": display_path(path), "mode": mode, "gating": bool(gating), "entries": [], "counts": {},
           "regressions": 0}
    if section is None:
        out["status"] = "no baseline"
        out["entries"] = [{"name": f["name"], "baseline": None, "now": f["value"], "tolerance": None,
                           "sense": f["sense"], "status": "new"} for f in figures]
    else:
        out["status"] = "compared"
        base = section.get("figures", {})
        now_names = set()
        for f in figures:
            now_names.add(f["name"])
            if f["name"] not in base:
                out["entries"].append({"name": f["name"], "baseline": None, "now": f["value"],
                                       "tolerance": None, "sense": f["sense"], "status": "new"})
                continue
            b = base[f["name"]]["value"]
            out["entries"].append({"name": f["name"], "baseline": b, "now": f["value"],
                                   "tolerance": width(f, b if b is not None else 0.0),
                                   "sense": f["sense"], "status": judge(f, b)})
        for name, b in base.items():
            if name not in now_names:
                out["entries"].append({"name": name, "baseline": b["value"], "now": None,
                                       "tolerance": None, "sense": b.get("sense", "both"),
                                       "status": "missing"})
    rank = {s: i for i, s in enumerate(STATUS_ORDER)}
    out["entries"].sort(key=lambda e: rank[e["status"]])
    for e in out["entries"]:
        out["counts"][e["status"]] = out["counts"].get(e["status"], 0) + 1
    if gating:
        out["regressions"] = sum(out["counts"].get(s, 0) for s in FAILING)
    return out


def _g(v) -> str:
    return "–" if v is None else f"{v:.6g}"


def lines(cmp: dict) -> list:
    """Printable lines: one per figure that is worse/changed/missing or better, then a summary."""
    out = []
    trend = not cmp["gating"]
    for e in cmp["entries"]:
        s = e["status"]
        if s in FAILING:
            word = "TREND " + s.upper() if trend else s.upper()
            out.append(f"{word}  {e['name']}: baseline {_g(e['baseline'])}, now {_g(e['now'])}, "
                       f"tolerance {_g(e['tolerance'])}")
        elif s == "better":
            what = "trend" if trend else "the baseline can be tightened"
            out.append(f"BETTER  {e['name']}: baseline {_g(e['baseline'])}, now {_g(e['now'])}, "
                       f"tolerance {_g(e['tolerance'])} ({what})")
    out.append(summary(cmp))
    return out


def summary(cmp: dict) -> str:
    if cmp["status"] == "no baseline":
        return (f"baseline: no baseline for mode {cmp['mode']} in {cmp['path']} "
                f"({len(cmp['entries'])} figures not compared)")
    c = cmp["counts"]
    parts = [f"{c[s]} {s}" for s in STATUS_ORDER if c.get(s)]
    kind = "trend (never gating)" if not cmp["gating"] else (
        "FAIL" if cmp["regressions"] else "pass")
    return f"baseline {kind}: {', '.join(parts) or 'no figures'} ({cmp['mode']}, {cmp['path']})"


# ---- writing -----------------------------------------------------------------------------------

def _entry(f: dict) -> dict:
    e = {"value": f["value"], "sense": f["sense"]}
    if f["sense"] == "centre":
        e["ref"] = f["ref"]
    e["rel"], e["abs"] = f["rel"], f["abs"]
    return e


def dumps(data: dict) -> str:
    """The baseline file's text: stable order, one figure per line."""
    out = ["{", f'  "case": {json.dumps(data.get("case", ""))},',
           f'  "note": {json.dumps(data.get("note", ""))},', '  "modes": {']
    modes = sorted(data.get("modes", {}))
    for i, mode in enumerate(modes):
        figs = data["modes"][mode].get("figures", {})
        out.append(f'    {json.dumps(mode)}: {{"figures": {{')
        names = list(figs)
        for j, name in enumerate(names):
            comma = "," if j < len(names) - 1 else ""
            out.append(f"      {json.dumps(name)}: {json.dumps(figs[name], allow_nan=False)}{comma}")
        out.append("    }}" + ("," if i < len(modes) - 1 else ""))
    out += ["  }", "}", ""]
    return "\n".join(out)


NOTE = ("Regression baseline: written only by an explicit update (case.py --update-baseline, "
        "ci/report --update-baselines); reviewed like code. Tolerances come from the case's "
        "baseline policy (rel, abs: width = max(rel |value|, abs)).")


def update(figures: list, path, mode: str, case: str) -> list:
    """Write figures as the baseline of mode; return lines saying what changed."""
    path = Path(path)
    data = load(path) or {"case": case, "modes": {}}
    data["case"], data["note"] = case, NOTE
    old = data.setdefault("modes", {}).get(mode, {}).get("figures", {})
    new = {f["name"]: _entry(f) for f in figures if f["value"] is not None
           and math.isfinite(f["value"])}
    msgs = []
    for name, e in new.items():
        if name not in old:
            msgs.append(f"added    {name}: {_g(e['value'])}")
        elif old[name] != e:
            o = old[name]
            what = [f"{_g(o.get('value'))} -> {_g(e['value'])}"] if o.get("value") != e["value"] else []
            if (o.get("rel"), o.get("abs")) != (e["rel"], e["abs"]):
                what.append(f"tolerance rel {o.get('rel')} abs {o.get('abs')} -> rel {e['rel']} "
                            f"abs {e['abs']}")
            if o.get("sense") != e["sense"]:
                what.append(f"sense {o.get('sense')} -> {e['sense']}")
            msgs.append(f"changed  {name}: {'; '.join(what)}")
    msgs += [f"removed  {name}: {_g(o.get('value'))}" for name, o in old.items() if name not in new]
    if not msgs and path.is_file():
        return [f"baseline {mode} unchanged: {display_path(path)}"]
    data["modes"][mode] = {"figures": new}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dumps(data))
    return msgs + [f"baseline {mode} written: {display_path(path)} ({len(new)} figures, {len(msgs)} changes)"]


def gate(figures: list, path, mode: str, case: str, write: bool = False, gating: bool = True):
    """Write the baseline first if asked (write=True), then compare: (comparison, lines to print)."""
    out = update(figures, path, mode, case) if write else []
    cmp = compare(figures, path, mode, gating=gating)
    return cmp, out + lines(cmp)


# ---- command line: baselines from reports already written ---------------------------------------

def case_modules(verification_root) -> dict:
    """{CASE name: (case.py path, BASELINE policy or None)} for every verification/*/case.py."""
    import importlib.util
    out = {}
    root = Path(verification_root)
    for p in sorted(set(root.glob("*/case.py")) | set(root.glob("*/*/case.py"))):
        if "harness" in p.parts:
            continue
        spec = importlib.util.spec_from_file_location(f"_case_{p.parent.name}", p)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        case = getattr(mod, "CASE", p.parent.name)  # a harness.case.Case, or a case's name
        out[getattr(case, "name", case)] = (p, getattr(mod, "BASELINE", None) or getattr(case, "baseline", None))
    return out


def main(argv=None) -> int:
    """update: write each case's baseline from a report it already wrote (no solver run);
    check: compare those reports with the committed baselines again. Mode from each result.json."""
    import argparse
    ap = argparse.ArgumentParser(description="Regression baselines from written reports: "
                                 "update (write baseline.json) or check (compare), no solver run")
    ap.add_argument("action", choices=("update", "check"))
    ap.add_argument("--reports", required=True, help="reports root holding <kind>/<case>/result.json")
    ap.add_argument("--section", help="baseline section to write/compare (default: the result's mode)")
    ap.add_argument("cases", nargs="*", help="case names (default: every case with a report)")
    args = ap.parse_intermixed_args(argv)  # `update --reports DIR CASE...` as well as `--reports DIR update CASE...`
    cases = case_modules(Path(__file__).resolve().parents[1])
    status = 0
    unknown = [c for c in args.cases if c not in cases]
    if unknown:
        print(f"baseline.py: no verification case named {', '.join(unknown)} (cases: {', '.join(sorted(cases))})")
        return 2
    seen = set()
    for res_path in sorted(Path(args.reports).glob("*/*/result.json")):
        result = json.loads(res_path.read_text())
        name = result.get("case")
        if name not in cases or (args.cases and name not in args.cases):
            continue
        seen.add(name)
        _, policy = cases[name]
        if policy is None:
            print(f"[{name}] no baseline policy: skipped")
            continue
        section = args.section or result["mode"]
        figs = figures_from_result(result, policy)
        if args.action == "update":
            if not all(t.get("pass") for t in result.get("thresholds", [])) or not result.get("thresholds"):
                print(f"[{name}] baseline NOT updated: the report fails its thresholds ({res_path})")
                status = 1
                continue
            for line in update(figs, policy.path, section, name):
                print(f"[{name}] {line}")
        else:
            cmp = compare(figs, policy.path, section, gating=policy.gating)
            for line in lines(cmp):
                print(f"[{name}] {line}")
            status |= 1 if cmp["regressions"] else 0
    missing = [c for c in args.cases if c not in seen]
    if missing or not seen:
        print(f"baseline.py: no report under {args.reports} for {', '.join(missing) or 'any verification case'}")
        return 2
    return status


if __name__ == "__main__":
    import sys
    sys.exit(main())
