#!/usr/bin/python3
"""Hole Erosion Test (HET) validation report of one set of runs: the paper's section 3 (Figs. 4-7).

    /usr/bin/python3 validation/het/report.py --runs DIR1 DIR2 DIR3 [--extra-runs DIR...] \
        --reports REPORTS --mode reduced|full [--window SECONDS]

Inputs
    --runs        run directories (the paper: one sample at each cohesion C/d = 0.25, 1.01, 2.53 N/m),
                  each written by `lbde run` + validation/het/run_het.py (analysis/rundata.py lists the
                  files); runs of several seeds are paired by the seed in het_meta.json.
    --extra-runs  further studies (e.g. a sweep in dP that locates the onset of erosion): tabulated,
                  and plotted as the final eroded fraction against dP and against tau0 t / (C/d).
Outputs (REPORTS/validation/het/)
    result.json (the harness schema, kind "validation", with "findings" and "tally"), report.md,
    report.html (self-contained, figures inlined) and the figures as PNG.

What is judged: each run is measured as the campaign measures it (analyse_run.py, analysis/measure.py:
M_s, the measured drop dP_s, the fixed fit window, non-overlapping rate windows), and the paper's
findings get the campaign's verdicts (analysis/verdicts.py: exact and equivalence tests over the
samples, alpha = 0.05). One sample per cohesion cannot decide the tests over samples: those findings
come out undecided, with the smallest effect their n could decide; the campaign (case.py) is the
validation. The report's own verdict fails only when the pipeline fails (a run not measured, or one
that ended neither ok nor diverged), never on a finding. The exit status is 0 whenever the report was
written and non-zero only on a real error (unreadable input, missing files or keys: 2; else 1).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import traceback
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parents[1] / "verification"))
import analyse_run  # noqa: E402
from analysis import rundata, verdicts  # noqa: E402
from harness import figures as hfig  # noqa: E402
from harness import report as hreport  # noqa: E402
from het_report import verdict_report as vrep  # noqa: E402
from het_report.common import ONSET_FRACTION, label, num  # noqa: E402
from het_report.figures import (fig_bond_failures, fig_diameter, fig_eroded_fraction, fig_extra,  # noqa: E402
                                fig_profiles, fig_snapshots, fig_study_series)
from het_report.prose import (REFERENCE, WAN_FELL_CE, WAN_FELL_TEXT, WOLF_CREEK_I, damping_text,  # noqa: E402
                              diagnosis, method_notes, onset_text)
from het_report.tables import extra_row, parameters, performance_rows  # noqa: E402

CASE = "het"
TITLE = "Hole Erosion Test: piping erosion of a cohesive 2D disk packing (paper Figs. 4-7)"


def _measure(run_dir, window):
    """One run measured once: its analysis.json record (the campaign's measurement; a run without a
    seed is its own sample) and its pipeline analysis for the figures (a run without particle
    snapshots is an input error here)."""
    rec, a = analyse_run.measure_run(Path(run_dir), window=window)
    if a is None:
        raise rundata.RunDataError(f"{run_dir}: no particle snapshots (status {rec.get('status')})")
    if rec.get("seed") is None:
        rec["seed"] = 0
    return rec, a


def judged_rows(recs: list) -> list:
    """result.json rows: the judged measurements of each run (N = windows in the fit)."""
    rows = []
    for r in sorted(recs, key=lambda x: (x["C"], x["seed"])):
        j = r.get("judge") or {}
        ln, pw = j.get("line") or {}, j.get("power") or {}
        rows.append({"N": int(j.get("fit_windows") or 0), "error": float("nan"), "observed_order": None,
                     "steps": int(r.get("steps") or 0), "wall_time_s": float(r.get("wall_time_s") or 0.0),
                     "mlups": 0.0, "run": r["tag"], "seed": r["seed"], "cohesion_over_d": r["C"], "dP": r["dP"],
                     "fraction_T": j.get("fraction_T"), "class_a": verdicts.run_class_a(r),
                     "k_d": ln.get("k_d") if ln.get("ok") else None, "tau_c": ln.get("tau_c") if ln.get("ok") else None,
                     "r2": ln.get("r2") if ln.get("ok") else None, "m": pw.get("m") if pw.get("ok") else None,
                     "lag_s": j.get("lag"), "max_u_over_c": j.get("max_u_over_c"),
                     "t_025": (r.get("t25") or {}).get("value"), "t_050": (r.get("t50") or {}).get("value")})
    return [{"name": "runs (N = rate windows in the eq. 9 fit, error = nan)", "rows": rows}]


def build(run_dirs, extra_dirs, mode: str, window: float | None):
    measured = [_measure(d, window) for d in run_dirs]
    recs = [rec for rec, _ in measured]
    runs = sorted((a for _, a in measured), key=lambda a: a.cohesion)
    cohesions = sorted({r["C"] for r in recs})
    vs = verdicts.judge(recs)
    extra = [dict(extra_row(Path(d)), role="extra") for d in extra_dirs]
    if extra:  # the main runs are points of the same study (e.g. the paper's dP in a dP sweep)
        seen = {Path(d).resolve() for d in extra_dirs}
        extra = [dict(extra_row(Path(d)), role="main") for d in run_dirs if Path(d).resolve() not in seen] + extra

    pngs, figs = {}, []

    def add(name, fig, caption):
        if fig is not None:
            pngs[name] = hfig.png_bytes(fig)
            figs.append({"file": name, "caption": caption})

    lowest = runs[0]
    add("fig4_snapshots.png", fig_snapshots(lowest),
        f"Fig. 4 analogue, {label(lowest)}: fluid speed |u| (colour) from the fields_<step>.csv "
        "snapshots at up to four stages of erosion, with the disks still in the domain drawn as circles "
        "of their true radius (particles_series.csv at the nearest output step); dotted lines: sample "
        "ends x_in, x_out.")
    add("fig5_eroded_fraction.png", fig_eroded_fraction(runs),
        "Fig. 5 analogue: eroded mass fraction Me/M0 (mass that reached the outlet sink) against time for "
        "each cohesion; circles and squares mark the times to Me/M0 = 0.25 and 0.5 of finding (b).")
    add("rate_tau_windows.png", vrep.fig_rate_tau_windows(recs, cohesions),
        "Figs. 6-7 analogue, the judged measurement: erosion rate per unit pipe area from the sample's own loss "
        "M_s on non-overlapping windows against tau = R dP_s / L with the measured drop dP_s; filled: the fit "
        "window (first snapshot after onset to the rate's peak or D/H > 0.75, u/C <= 0.1), lines: eq. 9 fits.")
    add("pressure_share.png", vrep.fig_pressure_share(recs, cohesions),
        "dP_s / dP against time: the share of the imposed drop that the sample carries (mean pressure over the "
        "hole's cross-section at x_in and x_out); tau uses dP_s.")
    add("bonelli_D.png", vrep.fig_bonelli(recs, lowest.H, cohesions),
        "Hole diameter D/H measured (solid) and the Bonelli & Brivois (2008) HET interpretation model fitted "
        "on the fit window (dashed).")
    add("step_control.png", vrep.fig_step_control(recs, cohesions, (recs[0].get("choices") or {}).get("run.max_mach")),
        "u/C (the paper's M), the LB step n in DE steps and lambda+ against time (run.max_mach).")
    add("hole_diameter.png", fig_diameter(runs),
        "Mean hole diameter D/H from the solid-fraction profile (markers) and from the eroded mass "
        "(dashed, D_mass = d_h + Me/(rho_d L t)), with the 75 % limit of the eq. 10 evaluation.")
    if lowest.run.snapshots:
        add("profiles.png", fig_profiles(lowest),
            f"Solid-fraction profiles phi_w(y) across the sample for {label(lowest)} at five times, and "
            "the hole threshold (half the intact solid fraction).")
    add("bond_failures.png", fig_bond_failures(runs),
        "Bond failures (bond_breaks.csv) against time and position along the sample for each cohesion: "
        "grain-to-wall bonds (crosses), which hold the sample in the box, and grain-to-grain bonds (dots); "
        "vertical lines: times to Me/M0 = 0.25 and 0.5.")
    if extra:
        add("study_eroded_fraction.png", fig_study_series(extra),
            "Studies: eroded mass fraction Me/M0 against time for the main runs and every extra run "
            "(damping study: the same samples with the DE damping off; onset study: other pressure drops).")
        add("extra_runs.png", fig_extra(extra),
            "Onset study: final eroded fraction Me/M0 against the pressure drop and against "
            f"tau0 t/(C/d), the initial wall shear force on one grain over its bond strength; dotted: "
            f"the {ONSET_FRACTION:g} level taken as onset of erosion.")

    analysed = [r for r in recs if (r.get("judge") or {}).get("line") is not None and r.get("status") == "ok"
                or r.get("status") == "diverged"]
    bad = [r["tag"] for r in recs if r.get("status") not in ("ok", "diverged")]
    thresholds = [{"name": "pipeline: every run measured with the campaign's measurements (analyse_run.py)",
                   "value": float(len(analysed)), "limit": f"== {len(recs)}", "pass": len(analysed) == len(recs)},
                  {"name": "pipeline: every run ended ok or diverged (a diverged run is a result, kept)",
                   "value": float(len(bad)), "limit": "== 0", "pass": not bad}]
    params = parameters(runs)
    variants = judged_rows(recs)
    if extra:
        keys = [k for k in extra[0] if not k.startswith("_")]
        variants.append({"name": "extra runs (studies)", "rows": [
            {"N": i, "error": float("nan"), "observed_order": None, "steps": 0, "wall_time_s": 0.0, "mlups": 0.0,
             **{k: e[k] for k in keys}} for i, e in enumerate(extra)]})
    result = hreport.make_result(CASE, TITLE, REFERENCE, params, variants, thresholds, figs, mode, kind="validation")
    result["findings"] = [v.as_dict() for v in vs]
    result["tally"] = verdicts.tally(vs)

    seeds = sorted({r["seed"] for r in recs})
    fh, frows = vrep.findings_table(vs)
    rh, rrows = vrep.run_rows(recs)
    blocks = [("h2", f"Findings: {vrep.tally_line(vs)}"),
              ("p", f"{len(recs)} run(s): {len(seeds)} sample(s) (seed {', '.join(map(str, seeds))}) x "
                    f"{len(cohesions)} cohesion(s) C/d = {', '.join(f'{c:g}' for c in cohesions)} N/m. The verdicts are "
                    "the campaign's (analysis/verdicts.py): exact and equivalence tests over the samples at alpha = "
                    "0.05, each with its n and the smallest effect that n decides. A set of runs of one sample "
                    "cannot decide a test over samples (a one-sided sign test needs 5 of 5 agreeing seeds for "
                    "p < 0.05): the validation is the campaign, validation/het/case.py. This report's verdict "
                    "fails only when the pipeline fails, never on a finding."),
              ("table", fh, frows),
              ("p", vrep.mach_text(recs) + " " + vrep.lag_text(recs)),
              ("h2", "What is compared"), ("p", REFERENCE["description"]),
              ("p", f"Reference: {REFERENCE['source']}"),
              ("h2", "The criteria, fixed before the runs (analysis/verdicts.py)"), ("p", vrep.criteria_text()),
              ("h2", "The measurements they judge (analysis/measure.py)"), ("p", vrep.measurement_text()),
              ("h2", "Per run"), ("table", rh, rrows)]
    diag = diagnosis(runs, vs)
    if diag:
        blocks += [("h2", "What did not come out")] + [("p", t) for t in diag]
    kd = [(r, (r.get("judge") or {}).get("line") or {}) for r in recs]
    kd = [(r, ln) for r, ln in kd if ln.get("ok") and ln.get("k_d") and ln["k_d"] > 0]
    blocks += [("h2", "Context: experimental erosion coefficients (Wan & Fell 2004)"),
               ("p", WAN_FELL_TEXT),
               ("table", ["quantity", "value [s/m]", "erosion rate index I"],
                [["Wan & Fell (2004): span of the erosion rate index groups",
                  f"{WAN_FELL_CE[0]:g} to {WAN_FELL_CE[1]:g}", "6 to 1"],
                 ["Wolf Creek Dam soils, HET (Wahl & Erdogan 2008)",
                  f"{10 ** -WOLF_CREEK_I[1]:.2g} to {10 ** -WOLF_CREEK_I[0]:.2g}",
                  f"{WOLF_CREEK_I[1]:g} to {WOLF_CREEK_I[0]:g}"]]
                + [[f"fitted k_d (eq. 9, measured dP_s), {r['tag']}", num(ln["k_d"], ".3g"),
                    num(-math.log10(ln["k_d"]), ".2f")] for r, ln in kd])]
    if extra:
        keys = [k for k in extra[0].keys() if not k.startswith("_")]
        blocks += [("h2", "Studies (extra runs)"),
                   ("p", "Runs passed with --extra-runs, with the main runs (role main) as further points "
                         "of each study: e.g. the damping study (the same samples and dP with Cundall's local "
                         "damping off) and the onset study (a sweep in dP). tau0 = (d_h/2) dP / L (eq. 10) is the "
                         "initial wall shear stress and tau0 t/(C/d) the initial shear force on one grain, tau0 d t, "
                         "over its bond strength (C/d) d.")]
        dt_ = damping_text(extra)
        if dt_:
            blocks += [("p", "Damping study:")] + [("p", t) for t in dt_]
        blocks += [("p", t) for t in onset_text(extra)]
        blocks.append(("table", keys, [[num(e[k]) if isinstance(e[k], float) else str(e[k]) for k in keys]
                                       for e in extra]))
    blocks += [("h2", "Performance (summary.json)"),
               ("table", ["run", "status", "simulated time [s]", "wall time [s]", "LB steps",
                          "LB steps/s", "MLUPS", "DE steps", "DE steps/s (DE steps / wall time)",
                          "DE disk-steps/s (solver)",
                          "share of a step: mapping / collide-stream / disk links and forces / DEM"],
                performance_rows(runs)),
               ("p", "Shares from the solver's timers (summary.json step_parts_s): mapping = disks on the "
                     "lattice, refill of uncovered nodes and the boundary links; collide-stream = the fluid "
                     "step with the domain boundaries; disk links and forces = bounce-back on the disk links "
                     "with the momentum exchange and the two-step force average; DEM = the DE sub-steps."),
               ("h2", "Parameters"),
               ("table", ["name", "value"], [[k, hreport.fmt(v)] for k, v in params.items()]),
               ("h2", "Method")] + [("p", t) for t in method_notes(runs)]
    blocks += [("p", "Run directories: " + ", ".join(f"`{a.run.path}`" for a in runs)
                + (("; extra: " + ", ".join(f"`{d}`" for d in extra_dirs)) if extra_dirs else "") + ".")]
    blocks.append(("h2", "Figures"))
    blocks += [("fig", f["file"], f["caption"]) for f in figs]
    return result, pngs, blocks, vs


def write(result, pngs, blocks, reports_root) -> Path:
    """result.json, report.md, report.html and the figures, through the harness's report writer."""
    return hreport.write_report(result, pngs, reports_root, blocks=blocks, prune=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", nargs="+", required=True, help="run directories (one per cohesion and seed)")
    ap.add_argument("--extra-runs", nargs="*", default=[], help="further study runs (e.g. a dP sweep)")
    ap.add_argument("--reports", required=True, help="reports root; writes <root>/validation/het/")
    ap.add_argument("--mode", choices=("reduced", "full"), default="full")
    ap.add_argument("--window", type=float, help="window W [s] of the rate (default: automatic)")
    args = ap.parse_args(argv)
    try:
        result, pngs, blocks, found = build(args.runs, args.extra_runs, args.mode, args.window)
        folder = write(result, pngs, blocks, args.reports)
    except (rundata.RunDataError, json.JSONDecodeError, OSError, ValueError, KeyError) as exc:
        print(f"[het] error: {exc}", file=sys.stderr)
        return 2
    except Exception:  # noqa: BLE001 - a real error: say where
        traceback.print_exc()
        return 1
    for v in found:
        print(f"[het] ({v.key}) {v.verdict.upper():15s} n = {v.n}: {v.statistic[:200]}")
    print(f"[het] findings: {vrep.tally_line(found)}")
    print(f"[het] verdict {result['verdict'].upper()} -> {folder / 'report.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
