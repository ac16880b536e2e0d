#!/usr/bin/python3
"""Galilean consistency of the coupling: a disk moving through fluid at rest feels the drag of the
fixed disk in the same channel seen from the disk's frame.

Physics
    Lab frame (moving_disk.toml): a disk of diameter D = 16 h moves at constant velocity U
    (motion = "imposed") along a channel of height H = 3 D whose walls are at rest, through fluid at
    rest: Zou-He velocity 0 behind it, pressure ahead. Re = U D / nu = 5, Ma = U / c_s = 0.027.
    Disk frame (moving_disk_frame.toml): the same disk held fixed; the walls move at -U (moving_wall,
    paper eq. 6), the fluid enters at -U ahead of the disk and starts at -U everywhere.
    Galilean invariance of the Navier-Stokes equations makes the two forces equal once the flow is
    steady in the disk's frame, provided the pressure far ahead of the disk is the same in both: the
    disk-frame outlet therefore carries the pressure the lab run finds behind the moving disk (the
    weakly compressible lattice fluid's forces scale with its local density; with both outlets at
    0 Pa the densities at the disk differ by ~1 %).

Reference
    The fixed-disk force itself (same code, disk frame). Lattice artefacts that differ between the
    frames: the moving disk covers and uncovers nodes (refilled with f^eq(mean neighbour density,
    surface velocity), Coupler::refill) and its staircase changes every step, while the fixed disk
    sits at one sub-node offset; the reference is therefore the mean over the sub-node offsets
    0, 1/4, 1/2, 3/4 of a node along x for simple bounce-back (its drag varies by ~2 % with the
    offset at D = 16 h), one offset for Bouzidi (offset dependence ~0.1 %).

Measured
    Mean force over the last whole number of node crossings spanning about one acoustic period
    4 L / c_s (the Zou-He sides ring), for both disk boundaries (coupling.bounce_back); the
    fluctuation of the moving disk's force around its running mean over one node crossing, per LB
    step (hydro_forces.csv fx_step, before the average) and with the two-step average of paper 2.2
    (column fx, coupling.average_two_steps = true), as a percentage of the mean. The disk's motion is
    imposed, so the average does not feed back: one run gives both series.
    Full mode adds a Mach-number sweep (U = C/32, C/64, C/128 at the same Re; Bouzidi) showing that
    the remaining frame difference is an O(Ma) lattice effect.

Threshold
    |F_moving - F_fixed| / |F_fixed| <= GALILEO_LIMIT = 2 % for each scheme at Ma = 0.027.
    Error budget (harness/budget.py): the frame difference is a discretization error (Galilean
    invariance is exact for the continuum) against the fixed-disk reference; its iteration error is
    the remaining change of the difference itself over the whole averaging windows of the run (the
    runs stop at a fixed step, the disk near the channel's end), from the geometric rate of its
    successive changes (harness/budget.tail_estimate), <= 1 % of the frame difference; round-off
    floor not measured (a perturbed pair of runs costs as much as the case).

Channel length
    The start-up transient decays on the viscous time of the channel, about (H/2)^2 / nu = 6 s, not
    per acoustic window: the channel (112 mm) is long enough for the disk to run 23 s, four of those
    times, so that the frame difference has settled to within its iteration budget by the last
    window (a 56 mm channel left 2.6 % of the difference, against the 1 % allowed).
"""
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, budget, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "Moving disk against fixed disk in the disk's frame (Galilean consistency)"
LAB = HERE / "moving_disk.toml"
FRAME = HERE / "moving_disk_frame.toml"
GALILEO_LIMIT = 0.02
OFFSETS = {"simple": [0.0, 0.25, 0.5, 0.75], "bouzidi": [0.0]}  # sub-node shifts of the fixed disk, x h
SCHEMES = [("bouzidi", "Bouzidi interpolated bounce-back"), ("simple", "simple bounce-back (Ladd)")]
MACH_SWEEP = [32, 64, 128]  # C / U (full mode, Bouzidi)
ITER_WINDOWS = 8            # window means the iteration error is estimated from (error budget)

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure",))

REFERENCE = {
    "description": "Steady drag on a disk moving at U through fluid at rest in a channel with walls at "
                   "rest, against the drag on the same disk held fixed with the walls moving at -U and "
                   "inflow -U (the disk's frame); and the fluctuation of the moving disk's force from "
                   "covering/uncovering nodes, with and without the two-step average.",
    "source": "Galilean invariance of the Navier-Stokes equations; Ladd, J. Fluid Mech. 271 (1994) 285 "
              "(moving bounce-back, paper eq. 6); Bouzidi, Firdaouss & Lallemand, Phys. Fluids 13 (2001) "
              "3452; Wen, Zhang, Tang, Wang & Fang, J. Comput. Phys. 266 (2014) 161 (Galilean issues of "
              "the momentum exchange); Peng, Teng, Hwang, Guo & Wang, Comput. Math. Appl. 72 (2016) 349 "
              "(refilling)",
}
CASE = Case("moving_disk", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def read_forces(run):
    a = runner.read_csv(run.out / "hydro_forces.csv")
    return {"step": a["step"], "t": a["time"], "fx": a["fx"], "fx_step": a["fx_step"]}


def fluctuation(f, window, period):
    """rms and max of (f - running mean over one node crossing) / |mean| in the last `window` rows."""
    seg = f[-window - period:]
    kern = np.ones(period) / period
    trend = np.convolve(seg, kern, mode="valid")          # trend[i] = mean of seg[i : i + period]
    centred = seg[period // 2: period // 2 + len(trend)]  # the sample in the middle of each mean
    dev = (centred - trend)[-window:] / abs(seg[-window:].mean())
    return float(np.sqrt(np.mean(dev**2))), float(np.max(np.abs(dev)))


def window_means(fx, window: int) -> np.ndarray:
    """Means of the force over the last (at most ITER_WINDOWS) whole windows, oldest first."""
    k = min(ITER_WINDOWS, len(fx) // window)
    return np.array([fx[len(fx) - (i + 1) * window:len(fx) - i * window].mean() for i in reversed(range(k))])


def body(case):
    sc = runner.read_scene(LAB)
    h, nu, lam = sc["domain"]["h"], sc["fluid"]["nu"], sc["collision"]["lambda"]
    U = sc["particles"][0]["velocity"][0]
    D = 2 * sc["particles"][0]["radius"]
    x0 = sc["particles"][0]["x"]
    thick = 1.0  # dem.thickness default: DEM force = force per unit depth [N/m] x 1 m
    threads = case.threads or 1

    def geometry(lam_):
        dt = (lam_ - 0.5) * h * h / (3.0 * nu)  # paper 2.2
        u_lat = U * dt / h
        period = int(round(1.0 / u_lat))        # LB steps per node crossed
        steps = int(round(sc["run"]["steps"] * (lam - 0.5) / (lam_ - 0.5)))  # same physical time
        cs = h / dt / math.sqrt(3.0)
        acoustic = 4.0 * (sc["domain"]["lx"] - h) / cs / dt                 # quarter-wave period, steps
        window = max(1, int(round(acoustic / period))) * period
        return {"dt": dt, "u_lat": u_lat, "period": period, "steps": steps, "window": window}

    def run_pair(scheme, lam_, tag):
        g = geometry(lam_)
        lab = runner.run_scene(case.lbde, LAB, case.work / tag / "lab",
                               {"coupling.bounce_back": scheme, "collision.lambda": lam_, "run.steps": g["steps"],
                                "output.mean_last": g["window"] + g["window"] % 2},
                               threads=threads, load_fields=False)
        lat = lab.summary["lattice"]
        mean = runner.Fields.from_csv(lab.out / "fields_mean.csv", int(lat["nx"]), int(lat["ny"]))
        p_behind = float(mean.p[:, 0].mean())  # lab pressure at the velocity side behind the disk
        fl = read_forces(lab)
        x_mid = x0 + U * g["dt"] * (g["steps"] - g["window"] / 2)  # lab disk in the middle of the window
        fixed = []
        for off in OFFSETS[scheme] if tag.startswith("scheme") else [0.0]:
            fr = runner.run_scene(case.lbde, FRAME, case.work / tag / f"frame_{off:g}",
                                  {"coupling.bounce_back": scheme, "collision.lambda": lam_,
                                   "run.steps": g["steps"], "particles.0.x": x_mid + off * h,
                                   "boundary.left.pressure": p_behind, "fluid.pressure": p_behind},
                                  threads=threads, load_fields=False)
            fixed.append((fr, read_forces(fr)))
        w = g["window"]
        f_mov = float(fl["fx"][-w:].mean())
        f_fix = float(np.mean([f["fx"][-w:].mean() for _, f in fixed]))
        rms_avg, max_avg = fluctuation(fl["fx"], w, g["period"])
        rms_raw, max_raw = fluctuation(fl["fx_step"], w, g["period"])
        wall = lab.summary["wall_time_s"] + sum(fr.summary["wall_time_s"] for fr, _ in fixed)
        # error budget: the frame difference over successive windows and its remaining change from the geometric
        # rate of its successive changes (harness/budget.tail_estimate)
        m_mov = window_means(fl["fx"], w)
        m_fix = np.mean([window_means(f["fx"], w) for _, f in fixed], axis=0)
        seq = np.abs(m_mov - m_fix) / np.abs(m_fix)
        iteration, rate = budget.tail_estimate(seq)
        return {"lab": lab, "fl": fl, "fixed": fixed, "g": g, "F_moving_N": f_mov * thick, "F_fixed_N": f_fix * thick,
                "error": abs(f_mov - f_fix) / abs(f_fix), "p_behind_Pa": p_behind,
                "fluct_rms_raw": rms_raw, "fluct_max_raw": max_raw, "fluct_rms_avg": rms_avg,
                "fluct_max_avg": max_avg, "u_lattice": g["u_lat"], "lambda": lam_, "wall": wall,
                "iteration_error": iteration, "iteration_rate": rate, "difference_by_window": seq,
                "offsets": len(fixed)}

    results = {s: run_pair(s, lam, f"scheme_{s}") for s, _ in SCHEMES}
    n_nodes = int(round(D / h))
    variants, thr = [], []
    for s, label in SCHEMES:
        r = results[s]
        extra = {k: r[k] for k in ("F_moving_N", "F_fixed_N", "fluct_rms_raw", "fluct_max_raw", "fluct_rms_avg",
                                   "fluct_max_avg", "u_lattice", "lambda", "p_behind_Pa", "offsets")}
        row = report.make_row(n_nodes, r["error"], None, r["lab"], **extra)
        row["wall_time_s"] = r["wall"]
        variants.append({"name": label, "rows": [row]})
        thr.append(th.at_most(f"{label}: |F_moving - F_fixed| / |F_fixed|", r["error"], GALILEO_LIMIT))

    bud = budget.Budget()
    for s, label in SCHEMES:
        r = results[s]
        row = bud.add(f"{label}: |F_moving - F_fixed| / |F_fixed|", n_nodes, r["error"], r["error"],
                      "fixed disk in the disk's frame (Galilean invariance)", r["iteration_error"])
        row["rate of the window changes"] = r["iteration_rate"]
        row["difference over the last windows"] = ", ".join(f"{x:.4e}" for x in r["difference_by_window"])
    thr.append(bud.threshold())
    variants.append(bud.variant(roundoff="not measured (a perturbed pair of runs costs as much as the case)"))

    sweep = []
    if case.mode == "full":
        rows = []
        for m in MACH_SWEEP:
            dt_m = h / (m * U)                        # U dt / h = 1/m
            lam_m = 0.5 + 3.0 * nu * dt_m / h**2      # dt = (lambda - 1/2) h^2 / (3 nu)
            r = results["bouzidi"] if m == 64 else run_pair("bouzidi", lam_m, f"mach_{m}")
            sweep.append((m, r))
            row = report.make_row(n_nodes, r["error"], None, r["lab"], **{"C/U": m, "Ma = U/c_s": math.sqrt(3) / m,
                                                                          "lambda": lam_m})
            row["wall_time_s"] = r["wall"]
            rows.append(row)
        variants.append({"name": "Mach sweep (Bouzidi, Re = 5)", "rows": rows})
    fig, axes = figures.plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
    for ax, (s, label) in zip(axes, SCHEMES):
        r = results[s]
        fl, g = r["fl"], r["g"]
        k = 4 * g["period"]
        t = fl["t"][-k:]
        ax.plot(t, fl["fx_step"][-k:] * 1e3, lw=0.7, color="0.6", label="per LB step (fx_step)")
        ax.plot(t, fl["fx"][-k:] * 1e3, lw=1.2, label="two-step average (fx, paper 2.2)")
        ax.axhline(r["F_fixed_N"] * 1e3, color="k", ls=":", label="fixed disk, disk frame (mean)")
        ax.set_ylabel("F_x [mN]")
        ax.set_title(f"{label}: rms fluctuation {100 * r['fluct_rms_raw']:.2f} % per step, "
                     f"{100 * r['fluct_rms_avg']:.2f} % averaged", fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    axes[-1].set_xlabel("time t [s]")
    case.add_figure("fluctuation.png", fig,
                    "Force on the moving disk over its last four node "
                 "crossings: per LB step (before the average) and averaged over two steps, against the "
                 "mean force on the fixed disk in the disk's frame. Each crossing covers and uncovers a "
                 "column of nodes.")
    fig, ax = figures._new("Force on the moving and on the fixed disk")
    for s, label in SCHEMES:
        r = results[s]
        ax.plot(r["fl"]["t"], r["fl"]["fx"] * 1e3, lw=0.6, label=f"moving, {label}")
        fr, ff = r["fixed"][0]
        ax.plot(ff["t"], ff["fx"] * 1e3, lw=0.9, ls="--", label=f"fixed (disk frame), {label}")
    lo = min(r["F_moving_N"] for r in results.values()) * 1e3
    ax.set_ylim(lo * 1.3, lo * 0.7)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("F_x [mN]")
    ax.legend(fontsize=7)
    case.add_figure("history.png", fig,
                    "Two-step averaged force on the moving disk (lab frame) "
                 "and on the fixed disk (disk frame) over the whole run: the start rings (acoustic mode "
                 "between the Zou-He sides), the means are taken over the last acoustic period.")
    work = [{"label": label, "wall": [results[s]["wall"]], "error": [results[s]["error"]]} for s, label in SCHEMES]
    if sweep:
        work.append({"label": "Bouzidi, Mach sweep C/U = " + ", ".join(str(m) for m, _ in sweep),
                     "wall": [r["wall"] for _, r in sweep], "error": [r["error"] for _, r in sweep]})
    case.add_figure("work_precision.png", figures.work_precision_figure(
        work, ylabel="|F_moving - F_fixed| / |F_fixed| [-]", title="Work-precision of the frame comparison"),
                    "Frame discrepancy against the wall time of the "
                 "runs it needs (lab run + fixed-disk runs).")

    g = results["bouzidi"]["g"]
    params = {"D": f"{D:g} m ({n_nodes} h)", "H": f"{sc['domain']['ly']:g} m (3 D)", "L": f"{sc['domain']['lx']:g} m",
              "U": f"{U:g} m/s", "nu": f"{nu:g} m^2/s", "Re = U D / nu": U * D / nu,
              "lattice U dt/h": g["u_lat"], "Ma = U / c_s": g["u_lat"] * math.sqrt(3), "lambda": lam,
              "LB steps": g["steps"], "averaging window (steps)": g["window"],
              "node crossing (steps)": g["period"], "disk start x": f"{x0:g} m"}
    notes = [
        "Pressure level: the disk-frame outlet gauge pressure is set to the lab pressure at the velocity side "
        "behind the moving disk (averaged over one acoustic period after the lab run, output.mean_last), so "
        "that the pressure far ahead of the disk is 0 Pa in both frames. Exploration at Ma = 0.054 "
        "(C/U = 32) with both outlets at 0 Pa gave a 2.5 % frame difference, of which the density "
        "difference at the disk (1.1 %) explained half; matching the pressure level brought it to 1.5 % "
        "(Bouzidi).",
        "Momentum of covered and uncovered nodes is not given to the disk (paper eqs. 7-8 only; see "
        "coupling_conservation for its size). The fluctuation columns are rms and max of the force minus "
        "its running mean over one node crossing, over the averaging window, in fractions of the mean.",
    ]
    if sweep:
        notes.append("Mach sweep (Bouzidi): frame difference " + ", ".join(
            f"{r['error']:.2e} at C/U = {m}" for m, r in sweep) + ".")
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
