#!/usr/bin/python3
"""Rotating curved walls in time: a disk impulsively rotated in fluid at rest, against its analytic transient.

Physics
    A disk of radius a starts rotating at Omega at t = 0 (motion = "imposed") in fluid at rest
    (scene cylinder_startup.toml: a = 0.5 mm, nu = 1e-6 m^2/s, Omega = 4 rad/s, Re = Omega a^2/nu = 1,
    a periodic box of side 16 a; the run ends at t = a^2/nu, when the diffusion length 2 sqrt(nu t)
    = 2 a is far from the periodic images 7 a away). The moving curved boundary is the coupling's
    simple (Ladd) or Bouzidi interpolated bounce-back with the wall velocity Omega x r.

Reference (lbde_rotating_reference, GSL: gsl_sf_bessel_J1/Y1, gsl_integration_qagiu)
    The unbounded-fluid start-up by Weber's transform (Carslaw & Jaeger, Conduction of Heat in
    Solids, 2nd ed. (1959), sec. 13.6, for the heat analogue), in units a, a^2/nu, Omega a:
        u(r, t) = a/r + (2/pi) int_0^inf exp(-s^2 t) [J1(s r) Y1(s) - Y1(s r) J1(s)] / (J1^2 + Y1^2)(s) ds / s
        T(t) / (4 pi mu Omega a^2) = 1 + (2/pi^2) int_0^inf exp(-s^2 t) / (s (J1^2 + Y1^2)(s)) ds
    (the wall stress r d(u/r)/dr at r = a with the Wronskian J2 Y1 - J1 Y2 = 2/(pi x)); the steady
    torque 4 pi mu Omega a^2 (Batchelor 1967, sec. 4.5). The torque formula is checked against a
    fourth-order one-sided derivative of the u(r, t) integral at r = a (REF_LIMIT).

Measured
    |T(t)| from hydro_forces.csv (the two-step-averaged torque) at t nu/a^2 in SAMPLE_TIMES, and
    u_theta(r) at t = a^2/nu from fields_final.csv (azimuthal bins of width h over a + h <= r <= 4 a),
    for a/h = 5, 10, 20 (gate) and 40 (full), simple and Bouzidi bounce-back.

Thresholds (named constants below)
    Bouzidi: |T/T_ref - 1| at the finest a/h <= BOUZIDI_TORQUE_LIMIT for t nu/a^2 >= 0.2, and its LSQ
    order over a/h within BOUZIDI_ORDER there (second order; the impulsive start's t^-1/2 torque
    singularity is under-resolved at early times); profile relative L2 error at the finest a/h
    <= BOUZIDI_PROFILE_LIMIT. Simple: |T/T_ref - 1| at the finest a/h <= SIMPLE_TORQUE_LIMIT (first
    order, a staircase whose error jumps with the sub-grid geometry: no order asserted).

Not run by the solver here
    The issue's drum spin-up (zeros of J1) and circular Couette start-up (roots of J1(l) Y1(l b) -
    J1(l b) Y1(l), GSL Brent) need a curved outer wall, which the solver's boundaries (straight sides
    and disks) do not provide; the tool computes their references (`drum`, `couette`), and the case
    checks those references only (J1 zeros against tabulated values, the Couette roots' residuals).
"""
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, analysis, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "Rotating curved walls in time: impulsively rotated disk against the Weber-transform transient"
SCENE = HERE / "cylinder_startup.toml"
RESOLUTIONS = {"gate": [5, 10, 20], "full": [5, 10, 20, 40]}
SCHEMES = [("bouzidi", "Bouzidi interpolated bounce-back"), ("simple", "simple bounce-back (Ladd)")]
SAMPLE_TIMES = [0.05, 0.1, 0.2, 0.5, 1.0]   # t nu / a^2
JUDGED_FROM = 0.2                          # times judged: t nu/a^2 >= this

# --- thresholds, next to the reference they check ----------------------------------------
BOUZIDI_TORQUE_LIMIT = 2e-3    # |T/T_ref - 1| at a/h = 20 (measured 5e-4..9e-4)
BOUZIDI_ORDER = (1.5, 2.5)     # LSQ order over a/h of the torque error (second-order boundary)
BOUZIDI_PROFILE_LIMIT = 1e-2   # relative L2 error of u_theta(r) at t = a^2/nu, finest a/h
SIMPLE_TORQUE_LIMIT = 2.5e-2   # |T/T_ref - 1| at the finest a/h (first-order staircase)
REF_LIMIT = 1e-8               # closed-form torque vs the derivative of the u(r, t) integral
J1_ZEROS = [3.8317059702075123, 7.0155866698156188, 10.173468135062723]  # Abramowitz & Stegun, table 9.5
ZERO_LIMIT = 1e-12
COUETTE_B = 2.0

BASELINE = bl.Policy(path=HERE / "baseline.json", rows=False,
                     why="Thresholds only: every figure is checked against its reference.")
REFERENCE = {
    "description": "Torque on a disk impulsively rotated in fluid at rest against time, and the azimuthal "
                   "velocity profile at t = a^2/nu, against the unbounded-fluid transient by Weber's transform "
                   "(GSL Bessel functions and quadrature).",
    "source": "Carslaw & Jaeger, Conduction of Heat in Solids, 2nd ed. (1959), sec. 13.6; Batchelor, An "
              "Introduction to Fluid Dynamics (1967), sec. 4.5; Bouzidi, Firdaouss & Lallemand, Phys. Fluids 13, "
              "3452 (2001); Ladd, J. Fluid Mech. 271, 285 (1994)",
}
CASE = Case("rotating_walls", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def tool_path(lbde: Path) -> Path:
    return runner.tool_path(lbde, "lbde_rotating_reference", "LBDE_ROTATING_REFERENCE")


def reference(exe, cmd, **kw):
    argv = [str(exe), cmd]
    for k, v in kw.items():
        argv += [f"--{k}", ",".join(map(repr, v)) if isinstance(v, list) else str(v)]
    proc = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        raise RuntimeError(f"lbde_rotating_reference failed: {' '.join(argv)}\n{proc.stderr}")
    return json.loads(proc.stdout)


def body(case):
    exe = tool_path(case.lbde)
    scene = runner.read_scene(SCENE)
    a = scene["particles"][0]["radius"]
    nu, rho, om = scene["fluid"]["nu"], scene["fluid"]["rho0"], scene["particles"][0]["omega"]
    cx, cy = scene["particles"][0]["x"], scene["particles"][0]["y"]
    t_visc = a * a / nu
    t_steady = 4 * math.pi * rho * nu * om * a * a   # steady torque per unit depth, Batchelor (1967) 4.5
    ns = RESOLUTIONS[case.mode]
    thr, variants = [], []

    # the reference itself
    ref = reference(exe, "cylinder", times=SAMPLE_TIMES, radii=[2.0])
    t_ref = np.array([r["torque"] for r in ref["rows"]])
    chk = reference(exe, "cylinder", times=[0.2, 1.0], radii=[1.0, 1.0005, 1.001, 1.0015, 1.002])
    worst = 0.0
    for r in chk["rows"]:
        g = [u / x for u, x in zip(r["u"], chk["radii"])]
        dg = (-25 * g[0] + 48 * g[1] - 36 * g[2] + 16 * g[3] - 3 * g[4]) / (12 * 0.0005)  # 4th-order one-sided
        worst = max(worst, abs(-dg / 2 - r["torque"]) / r["torque"])
    thr.append(th.at_most("reference: closed-form torque vs -r d(u/r)/dr / 2 of the velocity integral at r = a",
                          worst, REF_LIMIT))
    drum = reference(exe, "drum", times=[0.1], radii=[0.5], terms=3)
    thr.append(th.at_most("reference: gsl_sf_bessel_zero_J1 against Abramowitz & Stegun table 9.5 (first 3)",
                          max(abs(x - y) for x, y in zip(drum["zeros"], J1_ZEROS)), ZERO_LIMIT))
    cou = reference(exe, "couette", b=COUETTE_B, terms=5)
    from scipy.special import j1, y1  # an independent evaluation of the characteristic function
    res = max(abs(j1(l) * y1(l * COUETTE_B) - j1(l * COUETTE_B) * y1(l)) for l in cou["roots"])
    thr.append(th.at_most(f"reference: Couette roots (b = {COUETTE_B:g} a) residual |J1(l)Y1(lb) - J1(lb)Y1(l)| (scipy)",
                          res, ZERO_LIMIT))

    results, work = {}, []
    for scheme, label in SCHEMES:
        errs, prof_errs, runs, curves, profs = [], [], [], [], []
        for n in ns:
            steps = int(round(t_visc / ((scene["collision"]["lambda"] - 0.5) * (a / n) ** 2 / (3 * nu))))
            run = runner.run_scene(case.lbde, SCENE, case.work / scheme / f"a{n}",
                                   {"domain.nx": 16 * n, "run.steps": steps, "coupling.bounce_back": scheme},
                                   threads=case.threads)
            d = runner.read_csv(run.out / "hydro_forces.csv")
            t = np.asarray(d["time"], dtype=float) / t_visc
            tq = -np.asarray(d["torque"], dtype=float) / t_steady
            errs.append(np.interp(SAMPLE_TIMES, t, tq) / t_ref - 1)
            curves.append((t, tq))
            f = run.fields
            r = np.hypot(f.x - cx, f.y - cy)
            ut = (-(f.y - cy) * f.ux + (f.x - cx) * f.uy) / np.maximum(r, 1e-300)
            h = a / n
            edges = np.arange(a + h, 4 * a + 1e-12, h)
            mid, um = [], []
            for lo, hi in zip(edges[:-1], edges[1:]):
                sel = (r >= lo) & (r < hi)
                if sel.any():
                    mid.append(float(r[sel].mean() / a))
                    um.append(float(ut[sel].mean() / (om * a)))
            pr = reference(exe, "cylinder", times=[1.0], radii=mid)["rows"][0]["u"]
            prof_errs.append(analysis.rel_l2(np.array(um), np.array(pr)))
            profs.append((np.array(mid), np.array(um), np.array(pr)))
            runs.append(run)
        results[scheme] = (label, np.array(errs), prof_errs, runs, curves, profs)
        judged = [k for k, x in enumerate(SAMPLE_TIMES) if x >= JUDGED_FROM]
        rows = []
        for i, n in enumerate(ns):
            extra = {f"T/T_ref-1 at t*={x:g}": float(results[scheme][1][i][k]) for k, x in enumerate(SAMPLE_TIMES)}
            rows.append(report.make_row(n, float(np.max(np.abs(results[scheme][1][i][judged]))), None, runs[i],
                                        profile_rel_l2=prof_errs[i], **extra))
        variants.append({"name": f"{label}: a/h = N (error: max over t nu/a^2 >= {JUDGED_FROM:g} of |T/T_ref - 1|)",
                         "rows": rows})
        work.append({"label": label, "wall": [r_.summary["wall_time_s"] for r_ in runs],
                     "error": [float(np.max(np.abs(e[judged]))) for e in results[scheme][1]]})
        for k in judged:
            e_fin = abs(results[scheme][1][-1][k])
            if scheme == "bouzidi":
                thr.append(th.at_most(f"{label}: |T/T_ref - 1| at t nu/a^2 = {SAMPLE_TIMES[k]:g}, a/h = {ns[-1]}",
                                      e_fin, BOUZIDI_TORQUE_LIMIT))
                order = analysis.observed_order(ns, [abs(e[k]) for e in results[scheme][1]])
                thr.append(th.within(f"{label}: LSQ order of the torque error at t nu/a^2 = {SAMPLE_TIMES[k]:g}, "
                                     f"a/h = {ns[0]}..{ns[-1]}", order, *BOUZIDI_ORDER))
            else:
                thr.append(th.at_most(f"{label}: |T/T_ref - 1| at t nu/a^2 = {SAMPLE_TIMES[k]:g}, a/h = {ns[-1]}",
                                      e_fin, SIMPLE_TORQUE_LIMIT))
        if scheme == "bouzidi":
            thr.append(th.at_most(f"{label}: relative L2 error of u_theta(r) at t = a^2/nu, a/h = {ns[-1]}",
                                  prof_errs[-1], BOUZIDI_PROFILE_LIMIT))

    tt = np.geomspace(0.01, 1.0, 40)
    dense = reference(exe, "cylinder", times=list(tt), radii=[2.0])
    fig, ax = figures._new("Torque on the impulsively rotated disk")
    ax.semilogx(tt, [r["torque"] for r in dense["rows"]], "-", color="0.2", label="Weber transform (GSL)")
    for scheme, (label, errs, _, _, curves, _) in results.items():
        t, tq = curves[-1]
        ax.semilogx(t[1:], tq[1:], "--" if scheme == "simple" else "-.", lw=1, label=f"{label}, a/h = {ns[-1]}")
    ax.set_ylim(0.9, 3.0)
    figures.label_axes(ax, "t nu / a^2 [-]", "|T| / (4 pi mu Omega a^2) [-]", ax.get_title())
    case.add_figure("torque.png", fig, "Torque per unit depth against time, scaled by the steady value, from the "
                    "impulsive start to t = a^2/nu: the analytic transient and the solver at the finest resolution.")
    fig, ax = figures._new("Torque error against resolution")
    for scheme, (label, errs, *_rest) in results.items():
        for k, x in enumerate(SAMPLE_TIMES):
            if x >= JUDGED_FROM:
                ax.loglog(ns, np.maximum(np.abs(errs[:, k]), 1e-16), figures.MARKERS[k] + ("-" if scheme == "bouzidi" else ":"),
                          mfc="none", label=f"{label.split(' ')[0]}, t nu/a^2 = {x:g}")
    figures.label_axes(ax, "a / h [-]", "|T / T_ref - 1| [-]", ax.get_title(), legend_size=7)
    case.add_figure("convergence.png", fig, "Relative torque error at fixed times against a/h: Bouzidi second "
                    "order, simple bounce-back first order with a geometry-dependent coefficient.")
    fig, ax = figures._new(f"u_theta(r) at t = a^2/nu, a/h = {ns[-1]}")
    for scheme, (label, _, _, _, _, profs) in results.items():
        mid, um, pr = profs[-1]
        ax.plot(mid, um, "o" if scheme == "bouzidi" else "x", ms=3, mfc="none", label=label)
    ax.plot(mid, pr, "-", color="0.2", label="Weber transform (GSL)")
    figures.label_axes(ax, "r / a [-]", "u_theta / (Omega a) [-]", ax.get_title())
    case.add_figure("profile.png", fig, "Azimuthal velocity (bins of width h) at t = a^2/nu against the analytic "
                    "profile.")
    case.add_figure("work_precision.png", figures.work_precision_figure(work, ylabel="max |T/T_ref - 1| [-]"),
                    "Work-precision: the torque error (t nu/a^2 >= 0.2) against the solver's wall time.")
    params = {"a": f"{a:g} m", "box": f"{scene['domain']['lx']:g} m (16 a), periodic", "nu": f"{nu:g} m^2/s",
              "Omega": f"{om:g} rad/s", "Re = Omega a^2 / nu": om * a * a / nu, "lambda": scene["collision"]["lambda"],
              "t_end": f"a^2/nu = {t_visc:g} s", "a/h": str(ns), "sample times t nu/a^2": str(SAMPLE_TIMES),
              "Couette roots (b = 2a)": ", ".join(f"{x:.10g}" for x in cou["roots"])}
    notes = [
        "Early times (t nu/a^2 < 0.2) are shown but not judged: the torque of an impulsive start grows as "
        "t^-1/2 as t -> 0, and the boundary layer sqrt(nu t) is thinner than a few nodes there.",
        "The drum spin-up and circular Couette start-up of the issue need a curved outer wall; the solver's "
        "boundaries are straight sides and disks, so they are not run. Their references are in the tool and checked "
        "(zeros of J1, Couette roots); the start-up of the disk in (effectively) unbounded fluid is the transient of "
        "a rotating curved wall the solver can run.",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
