#!/usr/bin/python3
"""Rotating curved walls in time: three impulsive starts of circular walls, run by the solver, against
their analytic transients.

Physics (Re = Omega L^2 / nu = 1 in all three; lambda = 1, nu = 1e-6 m^2/s)
    1. Disk in unbounded fluid (cylinder_startup.toml): a disk of radius a = 0.5 mm starts rotating at
       Omega = 4 rad/s at t = 0 (motion = "imposed") in fluid at rest, a periodic box of side 16 a; the
       run ends at t = a^2/nu, when the diffusion length 2 sqrt(nu t) = 2 a is far from the images 7 a away.
    2. Drum spin-up (drum_spinup.toml, fluid-only): the fluid at rest in a circular container of radius
       R = 1 mm ([container]) whose wall starts rotating at Omega = 1 rad/s; the run ends at t = 0.15 R^2/nu.
    3. Circular Couette start-up (couette_startup.toml): the disk of (1), radius a, inside a fixed
       concentric container of radius b = 2 a; the run ends at t = a^2/nu (steady to 3e-5).
    The moving curved walls are the simple (Ladd) or Bouzidi interpolated bounce-back with the wall
    velocity Omega x r (paper eq. 6): the disks' (coupling/particle_boundary.*) and the container's
    (coupling/container_boundary.*), which share the link geometry and the per-link bounce-back.

Reference (lbde_rotating_reference, GSL)
    (1) Weber's transform (Carslaw & Jaeger, Conduction of Heat in Solids, 2nd ed. (1959), sec. 13.6, for
        the heat analogue), in units a, a^2/nu, Omega a (gsl_sf_bessel_J1/Y1, gsl_integration_qagiu):
            u(r, t) = a/r + (2/pi) int_0^inf exp(-s^2 t) [J1(s r) Y1(s) - Y1(s r) J1(s)] / (J1^2 + Y1^2)(s) ds / s
            T(t) / (4 pi mu Omega a^2) = 1 + (2/pi^2) int_0^inf exp(-s^2 t) / (s (J1^2 + Y1^2)(s)) ds
        the steady torque 4 pi mu Omega a^2 (Batchelor 1967, sec. 4.5); the torque formula is checked
        against a fourth-order one-sided derivative of the u(r, t) integral at r = a (REF_LIMIT).
    (2) u(r, t) = r + 2 sum_n J1(j_n r) / (j_n J0(j_n)) exp(-j_n^2 t), T / (4 pi mu Omega R^2) =
        sum_n exp(-j_n^2 t), j_n the zeros of J1 (gsl_sf_bessel_zero_J1), units R, R^2/nu, Omega R.
    (3) u = u_s - sum_n c_n phi_n(r) exp(-l_n^2 t), u_s = (b^2/r - r)/(b^2 - 1), phi_n = J1(l_n r) Y1(l_n)
        - J1(l_n) Y1(l_n r), l_n the roots of J1(l) Y1(l b) - J1(l b) Y1(l) (GSL Brent), c_n in closed
        form (transient_reference.cpp); torques on the inner disk and the outer wall, steady
        4 pi mu Omega a^2 b^2 / (b^2 - a^2).
    The series are checked before use (SERIES_LIMIT): fluid at rest at t -> 0, the drum torque against
    the derivative of its velocity series, the Couette inner torque at early times against the
    unbounded cylinder (1), the Couette torques at t = 50 a^2/nu against the steady value.

Measured
    Torques against time: (1) hydro_forces.csv (two-step-averaged), (2) container.csv, (3) hydro_forces.csv
    torque_step (inner) and container.csv (outer); azimuthal velocity profiles (rings of width h) from
    fields_final.csv at the end of each run. Resolutions a/h = 5, 10, 20 (1), R/h = 8, 16, 32 (2), a/h =
    10, 20, 40 (3) in gate mode; one more doubling of each in full mode. Simple and Bouzidi bounce-back.

Thresholds (named constants below, next to the reference)
    Bouzidi: |T/T_ref - 1| at the finest resolution and the LSQ order over the resolutions (second order,
    ORDER bands) at the judged times (from JUDGED_FROM: the impulsive start's t^-1/2 layer is under-resolved
    before), and the profile's relative L2 error. Simple: |T/T_ref - 1| and the profile error at the finest
    resolution (a first-order staircase whose error jumps with the sub-grid geometry: no order asserted).
"""
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, analysis, budget, figures, report, runner  # noqa: E402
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
# drum spin-up (drum_spinup.toml, fluid-only scene with a rotating [container])
DRUM_SCENE = HERE / "drum_spinup.toml"
DRUM_RESOLUTIONS = {"gate": [8, 16, 32], "full": [8, 16, 32, 64]}   # R/h
DRUM_T_END = 0.15                          # t nu / R^2 at the end of the run (profile time)
DRUM_SAMPLE_TIMES = [0.02, 0.05, 0.1, 0.15]
DRUM_JUDGED_FROM = 0.05
DRUM_BOUZIDI_TORQUE_LIMIT = 5e-3   # |T/T_ref - 1| at the finest R/h (measured 2.2e-3 at 32, 5.4e-4 at 64)
DRUM_BOUZIDI_ORDER = (1.5, 2.5)    # LSQ order over R/h of the Bouzidi torque error (second-order boundary; 2.2-2.4)
DRUM_BOUZIDI_PROFILE_LIMIT = 1e-3  # relative L2 error of u_theta(r) at t_end, finest R/h (1.6e-4 at 32)
DRUM_SIMPLE_TORQUE_LIMIT = 2e-2    # |T/T_ref - 1| at the finest R/h (staircase, no order asserted; 7.7e-3 at 32)
DRUM_SIMPLE_PROFILE_LIMIT = 5e-3   # (8.2e-4 at 32)
# circular Couette start-up (couette_startup.toml: imposed inner disk a, fixed [container] b = 2 a)
COUETTE_SCENE = HERE / "couette_startup.toml"
COUETTE_RESOLUTIONS = {"gate": [10, 20, 40], "full": [10, 20, 40, 80]}   # a/h (a/h = 5: a gap of 5 nodes, pre-asymptotic)
COUETTE_T_END = 1.0                         # t nu / a^2: steady to 3e-5
COUETTE_SAMPLE_TIMES = [0.02, 0.05, 0.1, 0.2, 0.5, 1.0]
COUETTE_INNER_FROM = 0.1                    # inner torque judged from this time: sqrt(nu t) >= 3 h at a/h = 10
                                            # (at 0.05, 2.2 h: the impulsive start's layer, order 1.4, shown only)
COUETTE_OUTER_FROM = 0.1                    # outer torque judged from this time (at 0.05 it is 3.5 % of steady)
COUETTE_BOUZIDI_TORQUE_LIMIT = 5e-3   # inner and outer, finest a/h (2.3e-3 at 40: outer at t* = 0.1; 5.8e-4 at 80)
COUETTE_BOUZIDI_ORDER = (1.5, 2.5)    # (1.87-2.05 over a/h = 10..40)
COUETTE_BOUZIDI_PROFILE_LIMIT = 1e-3  # (2.8e-4 at 40)
COUETTE_SIMPLE_TORQUE_LIMIT = 2e-2    # (3.9e-3 at 40, 9.4e-3 at 80: the staircase error is not monotone)
COUETTE_SIMPLE_PROFILE_LIMIT = 1e-2   # (2.8e-3 at 40)
SERIES_LIMIT = 1e-9   # the series' own checks: fluid at rest at t -> 0, Couette inner = unbounded cylinder early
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


def steps_for(scene, t_star, length, n):
    """LB steps to reach t = t_star length^2/nu at length/h = n: dt = (lambda - 1/2) h^2 / (3 nu)."""
    dt_star = (scene["collision"]["lambda"] - 0.5) / (3.0 * n * n)
    return int(round(t_star / dt_star)), dt_star


def azimuthal_bins(f, cx, cy, lo, hi, h, length, speed):
    """Mean u_theta of the fluid nodes in rings of width h over lo <= r < hi: (r/length, u/speed)."""
    r = np.hypot(f.x - cx, f.y - cy)
    ut = (-(f.y - cy) * f.ux + (f.x - cx) * f.uy) / np.maximum(r, 1e-300)
    mid, um = [], []
    for a, b in zip(np.arange(lo, hi - 1e-12, h), np.arange(lo, hi - 1e-12, h) + h):
        sel = (r >= a) & (r < b) & ~f.solid
        if sel.any():
            mid.append(float(r[sel].mean() / length))
            um.append(float(ut[sel].mean() / speed))
    return np.array(mid), np.array(um)


def series_checks(exe, thr):
    """The drum and Couette series checked against what they must be, before any run uses them."""
    d = reference(exe, "drum", times=[1e-4], radii=[0.25, 0.5, 0.75])
    thr.append(th.at_most("reference: drum series at t nu/R^2 = 1e-4, r/R = 0.25..0.75: |u| (fluid still at rest)",
                          max(abs(u) for u in d["rows"][0]["u"]), SERIES_LIMIT))
    # torque sum_n exp(-j_n^2 t) against -r d(u/r)/dr / 2 of the velocity series at r = R
    rr = [1.0, 0.9995, 0.999, 0.9985, 0.998]
    d = reference(exe, "drum", times=[0.05, 0.1], radii=rr)
    worst = 0.0
    for row in d["rows"]:
        g = [u / x for u, x in zip(row["u"], rr)]
        dg = (25 * g[0] - 48 * g[1] + 36 * g[2] - 16 * g[3] + 3 * g[4]) / (12 * 0.0005)  # 4th-order one-sided
        worst = max(worst, abs(dg / 2 - row["torque"]) / row["torque"])
    thr.append(th.at_most("reference: drum torque series vs r d(u/r)/dr / 2 of the velocity series at r = R",
                          worst, 1e-8))
    c = reference(exe, "couette", b=COUETTE_B, times=[1e-4], radii=[1.25, 1.5, 1.75])
    thr.append(th.at_most("reference: Couette series at t nu/a^2 = 1e-4, r/a = 1.25..1.75: |u| (fluid still at rest)",
                          max(abs(u) for u in c["rows"][0]["u"]), SERIES_LIMIT))
    c = reference(exe, "couette", b=COUETTE_B, times=[0.005, 0.01], radii=[1.5])
    cyl = reference(exe, "cylinder", times=[0.005, 0.01], radii=[1.5])
    thr.append(th.at_most("reference: Couette inner torque at t nu/a^2 = 0.005, 0.01 vs the unbounded cylinder "
                          "(Weber transform; the outer wall not yet felt)",
                          max(abs(a["torque_inner"] / b["torque"] - 1) for a, b in zip(c["rows"], cyl["rows"])),
                          SERIES_LIMIT))
    c = reference(exe, "couette", b=COUETTE_B, times=[50.0], radii=[1.5])
    st = COUETTE_B ** 2 / (COUETTE_B ** 2 - 1)   # 4 pi mu Omega a^2 b^2/(b^2 - a^2), in 4 pi mu Omega a^2
    thr.append(th.at_most("reference: Couette inner and outer torque at t nu/a^2 = 50 vs b^2/(b^2 - a^2)",
                          max(abs(c["rows"][0]["torque_inner"] / st - 1), abs(c["rows"][0]["torque_outer"] / st - 1)),
                          1e-12))


def judge_scheme(thr, label, what, ns, errs, times, judged_from, limit, order_band):
    """Thresholds of one curve family: |error| at the finest resolution, and (order_band) the LSQ order."""
    for k, x in enumerate(times):
        if x < judged_from:
            continue
        thr.append(th.at_most(f"{label}: {what} |T/T_ref - 1| at t* = {x:g}, N = {ns[-1]}", abs(errs[-1][k]), limit))
        if order_band:
            order = analysis.observed_order(ns, [abs(e[k]) for e in errs])
            thr.append(th.within(f"{label}: {what} LSQ order of the torque error at t* = {x:g}, N = {ns[0]}..{ns[-1]}",
                                 order, *order_band))


def run_drum(case, exe, thr, variants, work, figs, bud):
    scene = runner.read_scene(DRUM_SCENE)
    c = scene["container"]
    R, om, cx, cy = c["radius"], c["omega"], c["x"], c["y"]
    nu, rho = scene["fluid"]["nu"], scene["fluid"]["rho0"]
    t_steady = 4 * math.pi * rho * nu * om * R * R   # torque scale per unit depth, 4 pi mu Omega R^2
    ns = DRUM_RESOLUTIONS[case.mode]
    ref = reference(exe, "drum", times=DRUM_SAMPLE_TIMES, radii=[0.5])
    t_ref = np.array([r["torque"] for r in ref["rows"]])
    out = {}
    for scheme, label in SCHEMES:
        errs, prof_errs, runs, curves, profs = [], [], [], [], []
        for n in ns:
            steps, dt_star = steps_for(scene, DRUM_T_END, R, n)
            run = runner.run_scene(case.lbde, DRUM_SCENE, case.work / "drum" / scheme / f"R{n}",
                                   {"domain.nx": int(round(2.5 * n)), "run.steps": steps,
                                    "container.bounce_back": scheme}, threads=case.threads)
            d = runner.read_csv(run.out / "container.csv")
            t = np.asarray(d["time"], dtype=float) * nu / (R * R)
            tq = -np.asarray(d["torque"], dtype=float) / t_steady   # the fluid holds the wall back
            errs.append(np.interp(DRUM_SAMPLE_TIMES, t, tq) / t_ref - 1)
            curves.append((t, tq))
            h = R / n
            mid, um = azimuthal_bins(run.fields, cx, cy, 0.5 * h, R - h, h, R, om * R)
            pr = np.array(reference(exe, "drum", times=[steps * dt_star], radii=list(mid))["rows"][0]["u"])
            prof_errs.append(analysis.rel_l2(um, pr))
            profs.append((mid, um, pr))
            runs.append(run)
        errs = np.array(errs)
        judged = [k for k, x in enumerate(DRUM_SAMPLE_TIMES) if x >= DRUM_JUDGED_FROM]
        rows = [report.make_row(n, float(np.max(np.abs(errs[i][judged]))), None, runs[i], profile_rel_l2=prof_errs[i],
                                **{f"T/T_ref-1 at t*={x:g}": float(errs[i][k]) for k, x in enumerate(DRUM_SAMPLE_TIMES)})
                for i, n in enumerate(ns)]
        variants.append({"name": f"drum spin-up, {label}: R/h = N (error: max over t nu/R^2 >= {DRUM_JUDGED_FROM:g} "
                                 f"of |T/T_ref - 1|)", "rows": rows})
        work.append({"label": f"drum, {label}", "wall": [r_.summary["wall_time_s"] for r_ in runs],
                     "error": [float(np.max(np.abs(e[judged]))) for e in errs]})
        bz = scheme == "bouzidi"
        judge_scheme(thr, f"drum, {label}", "wall", ns, errs, DRUM_SAMPLE_TIMES, DRUM_JUDGED_FROM,
                     DRUM_BOUZIDI_TORQUE_LIMIT if bz else DRUM_SIMPLE_TORQUE_LIMIT, DRUM_BOUZIDI_ORDER if bz else None)
        thr.append(th.at_most(f"drum, {label}: relative L2 error of u_theta(r) at t nu/R^2 = {DRUM_T_END:g}, N = {ns[-1]}",
                              prof_errs[-1], DRUM_BOUZIDI_PROFILE_LIMIT if bz else DRUM_SIMPLE_PROFILE_LIMIT))
        for k in judged:
            e = abs(float(errs[-1][k]))
            bud.add(f"drum, {label}: |T/T_ref - 1| at t nu/R^2 = {DRUM_SAMPLE_TIMES[k]:g}", ns[-1], e, e,
                    "analytic (series in the zeros of J1)", None)
        bud.add(f"drum, {label}: relative L2 error of u_theta(r) at t nu/R^2 = {DRUM_T_END:g}", ns[-1], prof_errs[-1],
                prof_errs[-1], "analytic (series in the zeros of J1)", None)
        out[scheme] = (label, errs, curves, profs)
    tt = np.geomspace(0.005, DRUM_T_END, 40)
    dense = reference(exe, "drum", times=list(tt), radii=[0.5])
    fig, ax = figures._new("Drum spin-up: torque on the wall")
    ax.loglog(tt, [r["torque"] for r in dense["rows"]], "-", color="0.2", label="series in the zeros of J1 (GSL)")
    for scheme, (label, errs, curves, _) in out.items():
        t, tq = curves[-1]
        ax.loglog(t[1:], np.maximum(tq[1:], 1e-6), "--" if scheme == "simple" else "-.", lw=1, label=f"{label}, R/h = {ns[-1]}")
    ax.set_ylim(0.05, 20)
    figures.label_axes(ax, "t nu / R^2 [-]", "|T| / (4 pi mu Omega R^2) [-]", ax.get_title())
    figs.append(("drum_torque.png", fig, "Drum spin-up: torque per unit depth on the impulsively rotated wall against "
                 "time, in 4 pi mu Omega R^2: the series sum exp(-j_n^2 t nu/R^2) and the solver at the finest R/h."))
    fig, ax = figures._new("Drum spin-up: torque error against resolution")
    for scheme, (label, errs, _, _) in out.items():
        for k, x in enumerate(DRUM_SAMPLE_TIMES):
            if x >= DRUM_JUDGED_FROM:
                ax.loglog(ns, np.maximum(np.abs(errs[:, k]), 1e-16), figures.MARKERS[k] + ("-" if scheme == "bouzidi" else ":"),
                          mfc="none", label=f"{label.split(' ')[0]}, t nu/R^2 = {x:g}")
    figures.label_axes(ax, "R / h [-]", "|T / T_ref - 1| [-]", ax.get_title(), legend_size=7)
    figs.append(("drum_convergence.png", fig, "Drum spin-up: relative wall-torque error at fixed times against R/h."))
    fig, ax = figures._new(f"Drum spin-up: u_theta(r) at t nu/R^2 = {DRUM_T_END:g}, R/h = {ns[-1]}")
    for scheme, (label, _, _, profs) in out.items():
        mid, um, pr = profs[-1]
        ax.plot(mid, um, "o" if scheme == "bouzidi" else "x", ms=3, mfc="none", label=label)
    ax.plot(mid, pr, "-", color="0.2", label="series (GSL)")
    ax.plot(mid, mid, ":", color="0.5", label="rigid rotation")
    figures.label_axes(ax, "r / R [-]", "u_theta / (Omega R) [-]", ax.get_title())
    figs.append(("drum_profile.png", fig, "Drum spin-up: azimuthal velocity (rings of width h) at the end of the run "
                 "against the series."))
    return {"drum R": f"{R:g} m", "drum Omega": f"{om:g} rad/s", "drum Re = Omega R^2/nu": om * R * R / nu,
            "drum R/h": str(ns), "drum t_end": f"{DRUM_T_END:g} R^2/nu", "drum sample times t nu/R^2": str(DRUM_SAMPLE_TIMES)}


def run_couette(case, exe, thr, variants, work, figs, bud):
    scene = runner.read_scene(COUETTE_SCENE)
    p, c = scene["particles"][0], scene["container"]
    a, b, om, cx, cy = p["radius"], c["radius"], p["omega"], p["x"], p["y"]
    assert abs(b / a - COUETTE_B) < 1e-12, "couette_startup.toml: container radius must be COUETTE_B x the disk's"
    nu, rho = scene["fluid"]["nu"], scene["fluid"]["rho0"]
    t_scale = 4 * math.pi * rho * nu * om * a * a
    steady = COUETTE_B ** 2 / (COUETTE_B ** 2 - 1)   # 4 pi mu Omega a^2 b^2/(b^2 - a^2) in 4 pi mu Omega a^2
    ns = COUETTE_RESOLUTIONS[case.mode]
    ref = reference(exe, "couette", b=COUETTE_B, times=COUETTE_SAMPLE_TIMES, radii=[1.5])
    r_in = np.array([r["torque_inner"] for r in ref["rows"]])
    r_out = np.array([r["torque_outer"] for r in ref["rows"]])
    out = {}
    for scheme, label in SCHEMES:
        e_in, e_out, prof_errs, runs, curves, profs = [], [], [], [], [], []
        for n in ns:
            steps, dt_star = steps_for(scene, COUETTE_T_END, a, n)
            run = runner.run_scene(case.lbde, COUETTE_SCENE, case.work / "couette" / scheme / f"a{n}",
                                   {"domain.nx": 5 * n, "run.steps": steps, "coupling.bounce_back": scheme,
                                    "container.bounce_back": scheme}, threads=case.threads)
            d = runner.read_csv(run.out / "hydro_forces.csv")
            ti = np.asarray(d["time"], dtype=float) * nu / (a * a)
            tin = -np.asarray(d["torque_step"], dtype=float) / t_scale   # the fluid holds the disk back
            d = runner.read_csv(run.out / "container.csv")
            to = np.asarray(d["time"], dtype=float) * nu / (a * a)
            tout = np.asarray(d["torque"], dtype=float) / t_scale        # and drags the outer wall along
            e_in.append(np.interp(COUETTE_SAMPLE_TIMES, ti, tin) / r_in - 1)
            e_out.append(np.interp(COUETTE_SAMPLE_TIMES, to, tout) / r_out - 1)
            curves.append((ti, tin, to, tout))
            h = a / n
            mid, um = azimuthal_bins(run.fields, cx, cy, a + h, b - h, h, a, om * a)
            pr = np.array(reference(exe, "couette", b=COUETTE_B, times=[steps * dt_star], radii=list(mid))["rows"][0]["u"])
            prof_errs.append(analysis.rel_l2(um, pr))
            profs.append((mid, um, pr))
            runs.append(run)
        e_in, e_out = np.array(e_in), np.array(e_out)
        ji = [k for k, x in enumerate(COUETTE_SAMPLE_TIMES) if x >= COUETTE_INNER_FROM]
        jo = [k for k, x in enumerate(COUETTE_SAMPLE_TIMES) if x >= COUETTE_OUTER_FROM]
        rows = []
        for i, n in enumerate(ns):
            extra = {f"inner T/T_ref-1 at t*={x:g}": float(e_in[i][k]) for k, x in enumerate(COUETTE_SAMPLE_TIMES)}
            extra.update({f"outer T/T_ref-1 at t*={x:g}": float(e_out[i][k]) for k, x in enumerate(COUETTE_SAMPLE_TIMES)
                          if x >= COUETTE_OUTER_FROM})
            extra["final inner T/T_steady-1"] = float(curves[i][1][-1] / steady - 1)
            rows.append(report.make_row(n, float(max(np.max(np.abs(e_in[i][ji])), np.max(np.abs(e_out[i][jo])))), None,
                                        runs[i], profile_rel_l2=prof_errs[i], **extra))
        variants.append({"name": f"circular Couette start-up (b = {COUETTE_B:g} a), {label}: a/h = N (error: max of "
                                 f"|T/T_ref - 1|, inner from t nu/a^2 = {COUETTE_INNER_FROM:g}, outer from "
                                 f"{COUETTE_OUTER_FROM:g})", "rows": rows})
        work.append({"label": f"Couette, {label}", "wall": [r_.summary["wall_time_s"] for r_ in runs],
                     "error": [r_["error"] for r_ in rows]})
        bz = scheme == "bouzidi"
        lim = COUETTE_BOUZIDI_TORQUE_LIMIT if bz else COUETTE_SIMPLE_TORQUE_LIMIT
        band = COUETTE_BOUZIDI_ORDER if bz else None
        judge_scheme(thr, f"Couette, {label}", "inner disk", ns, e_in, COUETTE_SAMPLE_TIMES, COUETTE_INNER_FROM, lim, band)
        judge_scheme(thr, f"Couette, {label}", "outer wall", ns, e_out, COUETTE_SAMPLE_TIMES, COUETTE_OUTER_FROM, lim, band)
        thr.append(th.at_most(f"Couette, {label}: final torques vs the steady 4 pi mu Omega a^2 b^2/(b^2 - a^2), "
                              f"max of inner and outer |T/T_steady - 1|, N = {ns[-1]}",
                              max(abs(curves[-1][1][-1] / steady - 1), abs(curves[-1][3][-1] / steady - 1)), lim))
        thr.append(th.at_most(f"Couette, {label}: relative L2 error of u_theta(r) at t nu/a^2 = {COUETTE_T_END:g}, "
                              f"N = {ns[-1]}", prof_errs[-1],
                              COUETTE_BOUZIDI_PROFILE_LIMIT if bz else COUETTE_SIMPLE_PROFILE_LIMIT))
        for what, e_, js in (("inner disk", e_in, ji), ("outer wall", e_out, jo)):
            for k in js:
                e = abs(float(e_[-1][k]))
                bud.add(f"Couette, {label}: {what} |T/T_ref - 1| at t nu/a^2 = {COUETTE_SAMPLE_TIMES[k]:g}", ns[-1], e, e,
                        "analytic (series in the roots of J1(l) Y1(l b) - J1(l b) Y1(l))", None)
        bud.add(f"Couette, {label}: relative L2 error of u_theta(r) at t nu/a^2 = {COUETTE_T_END:g}", ns[-1],
                prof_errs[-1], prof_errs[-1], "analytic (Couette series)", None)
        out[scheme] = (label, e_in, e_out, curves, profs)
    tt = np.geomspace(0.005, COUETTE_T_END, 50)
    dense = reference(exe, "couette", b=COUETTE_B, times=list(tt), radii=[1.5])
    fig, ax = figures._new(f"Circular Couette start-up (b = {COUETTE_B:g} a): torques")
    ax.semilogx(tt, [r["torque_inner"] for r in dense["rows"]], "-", color="0.2", label="inner disk, series (GSL)")
    ax.semilogx(tt, [r["torque_outer"] for r in dense["rows"]], "-", color="0.55", label="outer wall, series (GSL)")
    for scheme, (label, _, _, curves, _) in out.items():
        ti, tin, to, tout = curves[-1]
        ls = "--" if scheme == "simple" else "-."
        ax.semilogx(ti[1:], tin[1:], ls, lw=1, label=f"inner, {label}, a/h = {ns[-1]}")
        ax.semilogx(to[1:], tout[1:], ls, lw=1, label=f"outer, {label}, a/h = {ns[-1]}")
    ax.axhline(steady, color="0.7", lw=0.8, ls=":")
    ax.set_ylim(0, 4)
    figures.label_axes(ax, "t nu / a^2 [-]", "|T| / (4 pi mu Omega a^2) [-]", ax.get_title(), legend_size=7)
    figs.append(("couette_torque.png", fig, "Circular Couette start-up: torque per unit depth on the rotating inner "
                 "disk and on the fixed outer wall against time, in 4 pi mu Omega a^2, with the steady value "
                 "b^2/(b^2 - a^2) (dotted): the eigenfunction series and the solver at the finest a/h."))
    fig, ax = figures._new("Circular Couette start-up: torque error against resolution")
    for scheme, (label, e_in, e_out, _, _) in out.items():
        ls = "-" if scheme == "bouzidi" else ":"
        for k, x in enumerate(COUETTE_SAMPLE_TIMES):
            if x in (0.1, 1.0):
                ax.loglog(ns, np.maximum(np.abs(e_in[:, k]), 1e-16), "o" + ls, mfc="none", label=f"{label.split(' ')[0]}, inner, t* = {x:g}")
                ax.loglog(ns, np.maximum(np.abs(e_out[:, k]), 1e-16), "s" + ls, mfc="none", label=f"{label.split(' ')[0]}, outer, t* = {x:g}")
    figures.label_axes(ax, "a / h [-]", "|T / T_ref - 1| [-]", ax.get_title(), legend_size=7)
    figs.append(("couette_convergence.png", fig, "Circular Couette start-up: relative torque errors (inner disk, "
                 "outer wall) at t nu/a^2 = 0.1 and 1 against a/h."))
    fig, ax = figures._new(f"Circular Couette: u_theta(r) at t nu/a^2 = {COUETTE_T_END:g}, a/h = {ns[-1]}")
    for scheme, (label, _, _, _, profs) in out.items():
        mid, um, pr = profs[-1]
        ax.plot(mid, um, "o" if scheme == "bouzidi" else "x", ms=3, mfc="none", label=label)
    ax.plot(mid, pr, "-", color="0.2", label="series (GSL)")
    figures.label_axes(ax, "r / a [-]", "u_theta / (Omega a) [-]", ax.get_title())
    figs.append(("couette_profile.png", fig, "Circular Couette: azimuthal velocity between the disk and the wall (rings "
                 "of width h) at the end of the run against the series (steady to 3e-5)."))
    return {"Couette a, b": f"{a:g} m, {b:g} m", "Couette Omega": f"{om:g} rad/s",
            "Couette Re = Omega a^2/nu": om * a * a / nu, "Couette a/h": str(ns),
            "Couette t_end": f"{COUETTE_T_END:g} a^2/nu", "Couette sample times t nu/a^2": str(COUETTE_SAMPLE_TIMES)}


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
        work.append({"label": f"disk in unbounded fluid, {label}", "wall": [r_.summary["wall_time_s"] for r_ in runs],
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

    series_checks(exe, thr)
    # error budget (harness/budget.py): every judged torque and profile error at the finest resolution is a time- and
    # grid-discretization error against its analytic transient; iteration error n/a (transient runs); round-off not
    # measured (it would repeat the finest runs)
    bud = budget.Budget()
    for scheme, (label, errs, prof_errs, *_rest) in results.items():
        for k, x in enumerate(SAMPLE_TIMES):
            if x >= JUDGED_FROM:
                e = abs(float(errs[-1][k]))
                bud.add(f"disk, {label}: |T/T_ref - 1| at t nu/a^2 = {x:g}", ns[-1], e, e, "analytic (Weber transform)", None)
        bud.add(f"disk, {label}: relative L2 error of u_theta(r) at t = a^2/nu", ns[-1], prof_errs[-1], prof_errs[-1],
                "analytic (Weber transform)", None)
    figs = []
    drum_params = run_drum(case, exe, thr, variants, work, figs, bud)
    couette_params = run_couette(case, exe, thr, variants, work, figs, bud)
    variants.append(bud.variant(roundoff="not measured (it would repeat the finest runs)"))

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
    for name, fig, caption in figs:
        case.add_figure(name, fig, caption)
    case.add_figure("work_precision.png", figures.work_precision_figure(work, ylabel="max |T/T_ref - 1| [-]"),
                    "Work-precision: the judged torque error of each problem and scheme (disk in unbounded fluid: "
                    "t nu/a^2 >= 0.2; drum: t nu/R^2 >= 0.05; Couette: the table's) against the solver's wall time.")
    params = {"a": f"{a:g} m", "box": f"{scene['domain']['lx']:g} m (16 a), periodic", "nu": f"{nu:g} m^2/s",
              "Omega": f"{om:g} rad/s", "Re = Omega a^2 / nu": om * a * a / nu, "lambda": scene["collision"]["lambda"],
              "t_end": f"a^2/nu = {t_visc:g} s", "a/h": str(ns), "sample times t nu/a^2": str(SAMPLE_TIMES),
              "Couette roots (b = 2a)": ", ".join(f"{x:.10g}" for x in cou["roots"]), **drum_params, **couette_params}
    notes = [
        "Early times (t nu/a^2 < 0.2) are shown but not judged: the torque of an impulsive start grows as "
        "t^-1/2 as t -> 0, and the boundary layer sqrt(nu t) is thinner than a few nodes there.",
        "Drum: t nu/R^2 = 0.02 is shown, not judged (the same impulsive-start layer). Couette: the inner torque is "
        f"judged from t nu/a^2 = {COUETTE_INNER_FROM:g} (sqrt(nu t) >= 3 h at a/h = 10; at 0.05 its Bouzidi LSQ "
        "order over a/h = 10..40 is 1.4, in the table), the outer one from the same time (at 0.05 it is 3.5 % of "
        "its steady value); a/h = 5 leaves 5 nodes across the gap, pre-asymptotic (Bouzidi order 4 from 5 to 10), "
        "so the Couette resolutions start at 10.",
        "The drum and the Couette outer wall are the solver's circular container ([container], coupling/"
        "container_boundary.*); the drum scene is fluid-only (no particles). The container's wall torque is the "
        "last step's link sum (container.csv), the disk's the two-step average (1) or the step's own (3).",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
