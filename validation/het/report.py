#!/usr/bin/python3
"""Hole Erosion Test (HET) validation report: the paper's section 3 (Figs. 4-7) from lbde runs.

    /usr/bin/python3 validation/het/report.py --runs DIR1 DIR2 DIR3 [--extra-runs DIR...] \
        --reports REPORTS --mode reduced|full [--window SECONDS]

Inputs
    --runs        one run directory per cohesion C/d (the paper: 0.25, 1.01, 2.53 N/m), each written
                  by `lbde run` + validation/het/run_het.py (see analysis/rundata.py for the files).
    --extra-runs  further studies (e.g. a sweep in dP that locates the onset of erosion): tabulated,
                  and plotted as the final eroded fraction against dP and against tau0 t / (C/d).
Outputs (REPORTS/validation/het/)
    result.json (the harness schema, kind "validation"), report.md, report.html (self-contained,
    figures inlined) and the figures as PNG.

What is checked: the paper's findings (a)-(e) (analysis/findings.py), each marked reproduced or not
with its numbers; the verdict is pass only if all five are reproduced. The exit status is 0 whenever
the report was written (whatever the verdict: the caller decides what gates) and non-zero only on a
real error (unreadable input, missing files or keys: 2; anything else: 1).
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
from analysis import findings, rundata  # noqa: E402
from analysis.pipeline import analyse_run  # noqa: E402
from harness import figures as hfig  # noqa: E402
from harness import report as hreport  # noqa: E402
from het_report.common import ONSET_FRACTION, label, num  # noqa: E402
from het_report.figures import (fig_bond_failures, fig_diameter, fig_eroded_fraction, fig_extra,  # noqa: E402
                                fig_profiles, fig_rate_tau, fig_rate_time, fig_snapshots, fig_study_series)
from het_report.prose import (REFERENCE, WAN_FELL_CE, WAN_FELL_TEXT, WOLF_CREEK_I, damping_text,  # noqa: E402
                              diagnosis, method_notes, onset_text)
from het_report.tables import extra_row, fit_rows, parameters, performance_rows, result_variants  # noqa: E402

CASE = "het"
TITLE = "Hole Erosion Test: piping erosion of a cohesive 2D disk packing (paper Figs. 4-7)"


def build(run_dirs, extra_dirs, mode: str, window: float | None):
    runs = [analyse_run(rundata.load_run(d), window=window) for d in run_dirs]
    runs.sort(key=lambda a: a.cohesion)
    extra = [dict(extra_row(Path(d)), role="extra") for d in extra_dirs]
    if extra:  # the main runs are points of the same study (e.g. the paper's dP in a dP sweep)
        seen = {Path(d).resolve() for d in extra_dirs}
        extra = [dict(extra_row(Path(d)), role="main") for d in run_dirs if Path(d).resolve() not in seen] + extra
    found = findings.evaluate(runs)
    thresholds = [fd.threshold() for fd in found]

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
        "Fig. 5 analogue: eroded mass fraction Me/M0 against time for each cohesion; circles and "
        "squares mark the times to Me/M0 = 0.25 and 0.5 of finding (b).")
    add("fig6_rate_time.png", fig_rate_time(runs),
        "Fig. 6 analogue: erosion rate per unit pipe area (1/A) dMe/dt, A = 2 L t, from the local "
        "least-squares slope over the window W; dots: the snapshot times used in the eq. 9 fit.")
    add("fig7_rate_tau.png", fig_rate_tau(runs),
        "Fig. 7 analogue: erosion rate against the wall shear stress tau = (D/2) dP / L (eq. 10) while "
        "D/H <= 0.75, with the least-squares fits of eq. 9 on the increasing part of the rate.")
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

    params = parameters(runs)
    result = hreport.make_result(CASE, TITLE, REFERENCE, params, result_variants(runs, extra), thresholds,
                                 figs, mode, kind="validation")

    kd_ok = [a.fit.k_d for a in runs if a.fit.ok and a.fit.k_d > 0]
    blocks = [("h2", "What is compared"), ("p", REFERENCE["description"]),
              ("p", f"Reference: {REFERENCE['source']}"),
              ("h2", "Findings of the paper (thresholds)"),
              ("p", "Each finding of the paper's section 3 is checked on the runs; the verdict is pass "
                    "only if all are reproduced. The limits quantify the paper's qualitative statements "
                    "(analysis/findings.py)."),
              ("table", ["finding", "measured", "limit", "verdict", "numbers"],
               [[f"({fd.key}) {fd.statement}", num(fd.value, ".4g"), fd.limit,
                 "REPRODUCED" if fd.reproduced else "NOT REPRODUCED", fd.details] for fd in found])]
    diag = diagnosis(runs, found)
    if diag:
        blocks += [("h2", "What did not come out")] + [("p", t) for t in diag]
    blocks += [("h2", "Erosion law fits (eq. 9) per cohesion"),
               ("table", ["cohesion", "k_d ± se [s/m]", "I = -log10 k_d", "tau_c ± se [Pa]", "R²",
                          "points", "t(Me/M0=0.25) [s]", "t(0.5) [s]", "final Me/M0",
                          "peak rate [kg m^-2 s^-1]", "window W [s]"], fit_rows(runs))]
    if len(kd_ok) >= 2:
        blocks.append(("p", f"Spread of k_d over the cohesions: max/min = {max(kd_ok) / min(kd_ok):.3g}."))
    blocks += [("h2", "Context: experimental erosion coefficients (Wan & Fell 2004)"),
               ("p", WAN_FELL_TEXT),
               ("table", ["quantity", "value [s/m]", "erosion rate index I"],
                [["Wan & Fell (2004): span of the erosion rate index groups",
                  f"{WAN_FELL_CE[0]:g} to {WAN_FELL_CE[1]:g}", "6 to 1"],
                 ["Wolf Creek Dam soils, HET (Wahl & Erdogan 2008)",
                  f"{10 ** -WOLF_CREEK_I[1]:.2g} to {10 ** -WOLF_CREEK_I[0]:.2g}",
                  f"{WOLF_CREEK_I[1]:g} to {WOLF_CREEK_I[0]:g}"]]
                + [[f"fitted k_d, {label(a)}", num(a.fit.k_d, ".3g"), num(-math.log10(a.fit.k_d), ".2f")]
                   for a in runs if a.fit.ok and a.fit.k_d > 0])]
    if extra:
        keys = [k for k in extra[0].keys() if not k.startswith("_")]
        blocks += [("h2", "Studies (extra runs)"),
                   ("p", "Runs passed with --extra-runs, with the main runs (role main) as further points "
                         "of each study: the damping study (the same samples and dP with Cundall's local "
                         "damping off) and the onset study (reduced mode: each cohesion that does not "
                         "erode at the paper's dP once more at twice that dP; full mode: a sweep in dP for "
                         "every cohesion). tau0 = (d_h/2) dP / L (eq. 10) is the initial wall shear stress and "
                         "tau0 t/(C/d) the initial shear force on one grain, tau0 d t, over its bond "
                         "strength (C/d) d.")]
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
    return result, pngs, blocks, found


def write(result, pngs, blocks, reports_root) -> Path:
    """result.json, report.md, report.html and the figures, through the harness's report writer."""
    return hreport.write_report(result, pngs, reports_root, blocks=blocks, prune=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", nargs="+", required=True, help="one run directory per cohesion")
    ap.add_argument("--extra-runs", nargs="*", default=[], help="further study runs (e.g. a dP sweep)")
    ap.add_argument("--reports", required=True, help="reports root; writes <root>/validation/het/")
    ap.add_argument("--mode", choices=("reduced", "full"), default="full")
    ap.add_argument("--window", type=float, help="window W [s] of the rate (default: automatic)")
    args = ap.parse_args(argv)
    try:
        result, pngs, blocks, found = build(args.runs, args.extra_runs, args.mode, args.window)
        folder = write(result, pngs, blocks, args.reports)
    except (rundata.RunDataError, json.JSONDecodeError, OSError, ValueError) as exc:
        print(f"[het] error: {exc}", file=sys.stderr)
        return 2
    except Exception:  # noqa: BLE001 - a real error: say where
        traceback.print_exc()
        return 1
    for fd in found:
        print(f"[het] {'REPRODUCED    ' if fd.reproduced else 'NOT REPRODUCED'} ({fd.key}) "
              f"{fd.statement}: {num(fd.value, '.4g')} (limit {fd.limit})")
    print(f"[het] verdict {result['verdict'].upper()} -> {folder / 'report.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
