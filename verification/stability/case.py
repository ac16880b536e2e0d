#!/usr/bin/python3
"""Stability on hard cases: BGK/TRT stability maps, hard-case refusals, divergence-scan cost.

Physics and scenes
    1. Stability maps over (lambda, Ma), Ma = u_max / c_s, c_s = 1/sqrt(3) (lattice units), for BGK and
       TRT (magic Lambda = 3/16), each cell run for a fixed number of steps:
       (a) shear_wave.toml: a doubly periodic shear wave advected across its crests, on 32 x 32
           nodes, initial u_x = A sin(k y), u_y = U0 (fluid.velocity_wave, fluid.velocity), k = 2 pi/L,
           an exact Navier-Stokes solution:
               u_x(y, t) = A sin(k (y - U0 t)) exp(-nu k^2 t),   u_y = U0
           (the shear-wave decay test of LB viscosity, e.g. Krueger et al., The Lattice Boltzmann Method,
           Springer 2017; advected as in Sterling & Chen, J. Comput. Phys. 123, 196 (1996)).
           A = SHEAR_FRACTION u_max, U0 = sqrt(u_max^2 - A^2), so the peak speed is u_max = Ma c_s.
           The uniform U0 is what makes the lattice Mach number count: the linear stability domain of
           LBGK shrinks as the mean velocity grows and lambda -> 1/2 (Sterling & Chen 1996; Lallemand &
           Luo, Phys. Rev. E 61, 6546 (2000)). A density seed 1e-5 (a sawtooth along x) excites every x
           mode. Stable: exit 0 and, after SHEAR_STEPS steps, max |u_x - u_analytic| <= A and
           |rho - 1| <= RHO_BOUND. Error: RMS of u_x - u_analytic over all nodes divided by A, at the
           snapshot nearest to one e-folding time 1/(nu k^2) (at most SHEAR_STEPS), where the decay is
           measurable.
       (b) the Schaefer-Turek disk-drag scene (verification/disk_drag/disk_drag.toml) at D/h = 10: the
           pair sets nu_lattice = (lambda - 1/2)/3 and the peak inflow u = Ma c_s, hence
           Re = U_mean D / nu = (2/3) u N / nu_lattice (from 0.08 to 4.6e4). Stable: exit 0 and the peak
           lattice speed over the run <= DISK_SPEED_BOUND x the peak inflow, after DISK_STEPS steps.
       Operating points of the project (lbde info of each verification scene with a fluid, the HET
       hole-flow estimate) are checked to lie in the safe region: the map cell at the next smaller
       grid lambda and the next larger grid Ma (the harder corner) must be stable in both maps.
    2. Hard cases: each handled (run, verified) or refused before the run (exit 2, one stderr line
       naming the key): Zou-He pressure ratios (zh_channel.toml), a disk faster than 0.1 C or smaller
       than 4 nodes across (disk_box.toml), DE step above the critical step, deep initial overlaps
       (disk_pair.toml); at run time a disk leaving the lattice (stopped, exit 3) or carried past
       0.1 C (warned once and recorded in summary.json; stopped at 0.5 C).
    3. Divergence-scan cost: wall time with run.divergence_every = 1 against 10^9, best of REPS
       repetitions, on a channel (poiseuille.toml, 128 x 256) and a coupled scene (disk_drag, D/h = 20).

Thresholds (named constants below, next to what they check).
"""
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import cli, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

CASE = "stability"
TITLE = "Stability on hard cases: BGK/TRT stability maps, hard-case refusals, divergence-scan cost"
SHEAR = HERE / "shear_wave.toml"
DISK = HERE.parent / "disk_drag" / "disk_drag.toml"
ZH = HERE / "zh_channel.toml"
BOX = HERE / "disk_box.toml"
PAIR = HERE / "disk_pair.toml"
POIS = HERE.parent / "poiseuille" / "poiseuille.toml"
CS = 1.0 / math.sqrt(3.0)
OPS = (("bgk", "BGK"), ("trt", "TRT, Lambda = 3/16"))
LAMBDAS = {"gate": [0.501, 0.55, 0.6, 0.8, 1.0, 2.0],
           "full": [0.5001, 0.501, 0.51, 0.55, 0.6, 0.8, 1.0, 1.5, 2.0]}
MACHS = {"gate": [0.01, 0.1, 0.4], "full": [0.01, 0.05, 0.1, 0.2, 0.3, 0.4]}
SHEAR_STEPS = 8000
SHEAR_FRACTION = 0.25      # A / u_max: the wave amplitude; the advection U0 = sqrt(u_max^2 - A^2)
SEED_DRHO = 1e-5           # sawtooth density seed along x
DISK_N = 10                # D / h of the disk map
DISK_STEPS = {"gate": 2000, "full": 3000}
ZH_RATIOS = {"gate": [1.5, 2.0, 3.0], "full": [1.5, 2.0, 3.0, 5.0, 10.0]}
REPS = {"gate": 3, "full": 5}
NEVER = 10**9

# --- thresholds, next to the reference they check ----------------------------------------------
RHO_BOUND = 0.05           # stable shear cell: |rho - 1| <= 5 % (seed 1e-5, Ma^2 density variations <= 0.16/3... )
DISK_SPEED_BOUND = 3.0     # stable disk cell: peak |u| <= 3 x peak inflow (potential flow past a disk: 2 x)
SHEAR_ERR_LIMIT = 0.02     # RMS error / A in the resolved, low-Mach corner (lambda >= 0.8, Ma <= 0.1), after
                           # one e-folding: O((k h)^2) = 4e-2/12 lattice viscosity error plus O(Ma^2) terms
SHEAR_ERR_CORNER = (0.8, 0.1)
ZH_FLUX_TOL = 0.05         # mass flux / lubrication flux H^3 (p_in - p_out)/(12 nu L) within 5 %
                           # (BGK lambda = 1.1 slip at H = 8 h: +2.9 %; weak inertia)
ZH_SPREAD_TOL = 0.05       # max - min of the column mass flux along x / mean (steady: uniform)
ZH_CHECKED_RATIO = 3.0     # ratios up to this one are thresholded (larger: reported)
DIV_COST_LIMIT = 2.0       # % of a step at the default cadence run.divergence_every = 200

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
# The divergence-scan cost is timing: not a baseline figure. A map cell that diverges stops where
# round-off growth crosses the detection level: its steps get 5 %; the rest is deterministic.
BASELINE = bl.Policy(path=HERE / "baseline.json",
                     row_id=("lambda", "Ma", "point", "model", "hard_case"), rules=[
    ("threshold: divergence scan*", bl.SKIP),
    ("divergence-scan cost*", bl.SKIP),
    ("map *: steps*", bl.Tol(rel=0.05)),
    ("map *: error_step*", bl.Tol(rel=0.05, sense="both")),
], why="Timings not compared; diverging map cells' stop step 5 %; the rest default.")

REFERENCE = {
    "description": "Stability maps (bounded after a fixed step count; for the shear wave also the RMS "
                   "error against the analytic decay) over lambda and the lattice Mach number, for "
                   "BGK and TRT, on an advected doubly periodic shear wave and the Schaefer-Turek disk; the project's operating "
                   "points must lie in the stable region. Hard inputs must be either run correctly or refused "
                   "before the run (exit 2, one line naming the key and what to change). The run-time "
                   "divergence scan must cost under 2 % of a step at its default cadence.",
    "source": "Sterling & Chen, J. Comput. Phys. 123, 196 (1996) (LBGK linear stability vs mean velocity); "
              "Lallemand & Luo, Phys. Rev. E 61, 6546 (2000); Ginzburg, Verhaeghe & d'Humieres, Commun. Comput. "
              "Phys. 3, 427 (2008) (TRT, magic Lambda); shear-wave decay: Krueger et al., The Lattice "
              "Boltzmann Method (Springer 2017); Zou & He, Phys. Fluids 9, 1591 (1997); "
              "Schaefer & Turek, Notes Numer. Fluid Mech. 52, 547 (1996); lubrication flux of a compressible "
              "channel at constant kinematic viscosity: Arkilic, Schmidt & Breuer, J. MEMS 6, 167 (1997)",
}


class Raw:
    """One lbde run that may fail: exit status, stderr, summary (or None), output folder."""

    def __init__(self, rc, stderr, cmd, summary, out, wall):
        self.rc, self.stderr, self.cmd, self.summary, self.out, self.wall = rc, stderr, cmd, summary, Path(out), wall

    @property
    def line(self):
        lines = [ln for ln in self.stderr.splitlines() if ln.strip()]
        return lines[0] if lines else ""

    @property
    def nlines(self):
        return len([ln for ln in self.stderr.splitlines() if ln.strip()])


def run_raw(lbde, scene, out, sets=None, unsets=(), threads=1, timeout_s=900.0):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    old = out / "summary.json"
    if old.exists():
        old.unlink()
    cmd = runner.build_command(Path(lbde), Path(scene), out, sets, threads)
    for u in unsets:
        cmd += ["--unset", u]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
    wall = time.perf_counter() - t0
    summary = json.loads(old.read_text()) if old.is_file() else None
    return Raw(proc.returncode, proc.stderr, cmd, summary, out, wall)


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, k] for k, name in enumerate(header)}


def fields(raw):
    lat = raw.summary["lattice"]
    return runner.Fields.from_csv(raw.out / "fields_final.csv", int(lat["nx"]), int(lat["ny"]))


# ---------------------------------------------------------------------------------------------
# 1a. the advected shear wave
def analytic_wave(y, t, A, U0, k, nu):
    """u_x of the advected shear wave (exact Navier-Stokes solution)."""
    return A * np.sin(k * (y - U0 * t)) * np.exp(-nu * k * k * t)


def shear_cell(args, model, lam, ma, scene):
    L = scene["domain"]["ly"]
    n = scene["domain"]["ny"]
    h = L / n
    nu = scene["fluid"]["nu"]
    dt = (lam - 0.5) * h * h / (3.0 * nu)
    C = h / dt
    u_max = ma * CS * C                      # SI
    A = SHEAR_FRACTION * u_max
    U0 = math.sqrt(u_max * u_max - A * A)
    k = 2.0 * math.pi / L
    steps = int(scene["run"]["steps"])
    e_fold = max(1, min(steps, int(round(1.0 / (nu * k * k * dt)))))  # steps to one e-folding of the decay
    rho0 = scene["fluid"]["rho0"]
    dp = rho0 * C * C / 3.0 * SEED_DRHO      # seed: sawtooth of SEED_DRHO in lattice density along x
    sets = {"collision.model": model, "collision.lambda": lam, "fluid.velocity": [0.0, U0],
            "fluid.velocity_wave": [A, 0.0], "output.fields_csv_every": e_fold,
            "fluid.pressure": -0.5 * dp, "fluid.pressure_gradient": [dp / scene["domain"]["lx"], 0.0]}
    raw = run_raw(args.lbde, SHEAR, args.work / "shear" / f"{model}_l{lam}_m{ma}", sets)
    cell = {"lambda": lam, "Ma": ma, "exit": raw.rc, "run": raw, "error": float("nan"), "stable": False,
            "wall": raw.wall, "Re": u_max * L / nu, "error_step": e_fold}
    if raw.rc != 0:
        return cell
    lat = raw.summary["lattice"]
    f = fields(raw)
    t = raw.summary["time"]
    dev = f.ux - analytic_wave(f.y, t, A, U0, k, nu)
    drho = np.abs(f.rho / rho0 - 1.0)
    finite = bool(np.all(np.isfinite(f.ux)) and np.all(np.isfinite(f.rho)))
    cell["max_dev_over_A"] = float(np.max(np.abs(dev)) / A) if finite else float("nan")
    cell["max_drho"] = float(drho.max()) if finite else float("nan")
    cell["stable"] = finite and cell["max_dev_over_A"] <= 1.0 and cell["max_drho"] <= RHO_BOUND
    snap_file = raw.out / f"fields_{e_fold:09d}.csv"
    snap = runner.Fields.from_csv(snap_file, int(lat["nx"]), int(lat["ny"])) if snap_file.exists() else f
    dev_e = snap.ux - analytic_wave(snap.y, e_fold * dt, A, U0, k, nu)
    if finite and np.all(np.isfinite(dev_e)):
        cell["error"] = float(np.sqrt(np.mean(dev_e * dev_e)) / A)
    return cell


# 1b. the disk-drag scene
def disk_cell(args, model, lam, ma, scene, steps):
    h = scene["domain"]["lx"] / (22 * DISK_N)
    um = scene["boundary"]["left"]["velocity"][0]
    u_lat = ma * CS
    nu = um * (lam - 0.5) * h / (3.0 * u_lat)   # u_lat = Um dt / h with dt = (lambda - 1/2) h^2 / (3 nu)
    H, D = scene["domain"]["ly"], 2.0 * scene["particles"][0]["radius"]
    u_mean = 2.0 * um / 3.0
    G = 12.0 * scene["fluid"]["rho0"] * nu * u_mean / (H * H)   # Poiseuille pressure gradient
    sets = {"domain.nx": 22 * DISK_N, "collision.model": model, "collision.lambda": lam, "fluid.nu": nu,
            "boundary.right.pressure": 0.0, "fluid.pressure": G * scene["domain"]["lx"],
            "fluid.pressure_gradient": [-G, 0.0], "run.steps": steps, "output.forces_every": 100,
            "output.monitor_every": 100}
    raw = run_raw(args.lbde, DISK, args.work / "disk" / f"{model}_l{lam}_m{ma}", sets, unsets=("run.time",))
    cell = {"lambda": lam, "Ma": ma, "exit": raw.rc, "run": raw, "stable": False, "wall": raw.wall,
            "Re": u_mean * D / nu, "error": float("nan")}
    if raw.rc != 0:
        return cell
    ts = read_csv(raw.out / "timeseries.csv")
    peak = float(np.max(ts["max_mach"]))          # lattice |u| / C
    cell["peak_over_inflow"] = peak / u_lat
    hf = read_csv(raw.out / "hydro_forces.csv")
    fx = hf["fx"][-1]
    cell["C_D"] = float(2.0 * fx / (scene["fluid"]["rho0"] * u_mean * u_mean * D))
    cell["stable"] = bool(np.isfinite(peak) and np.isfinite(fx) and cell["peak_over_inflow"] <= DISK_SPEED_BOUND)
    return cell


def safe_region(cells, lams, machs):
    """Per lambda: the largest Ma up to which every cell (at that lambda) is stable."""
    out = {}
    for lam in lams:
        best = None
        for ma in machs:
            if cells[(lam, ma)]["stable"]:
                best = ma
            else:
                break
        out[lam] = best
    return out


def bracket(point_lam, point_ma, lams, machs):
    """The harder corner: next smaller (or equal) grid lambda, next larger (or equal) grid Ma."""
    lg = max([l for l in lams if l <= point_lam + 1e-12], default=None)
    mg = min([m for m in machs if m >= point_ma - 1e-12], default=None)
    return lg, mg


def operating_points(lbde):
    """(label, model, lambda, Ma = u/c_s) of the project's scenes with a fluid (lbde info), plus the HET."""
    pts = []
    for toml in sorted(HERE.parent.glob("*/*.toml")):
        if toml.parent.name == "stability":
            continue
        proc = subprocess.run([str(lbde), "info", str(toml)], capture_output=True, text=True)
        if proc.returncode != 0:
            continue
        info = dict(ln.split(None, 1) if " " in ln else (ln, "") for ln in [])
        model = lam = mach = None
        for ln in proc.stdout.splitlines():
            if ln.startswith("collision"):
                part = ln.split(None, 1)[1]                      # "bgk, lambda = 1.1"
                model = part.split(",")[0].strip()
                lam = float(part.split("=")[1])
            if ln.startswith("Mach u_ref/C"):
                mach = float(ln.split()[2])
        del info
        if model is None:
            continue
        pts.append((f"{toml.parent.name}/{toml.name}", model, lam, mach * math.sqrt(3.0)))
    # disk_drag runs lambda 0.6 / 0.7 with u = 0.025 at N = 40 / 80 (its case.py)
    pts += [("disk_drag N = 40", "bgk", 0.6, 0.025 * math.sqrt(3.0)),
            ("disk_drag N = 80", "bgk", 0.7, 0.025 * math.sqrt(3.0))]
    # HET: lbde info's estimate is an empty channel of height ly (u/C = 0.83), not the HET's flow. The
    # flow goes through the drilled hole: Poiseuille in a slot of width d_h = 0.2 l/3 over the sample
    # length 2l/3 under dP = 0.2 Pa: u_max = (dP / (2l/3)) d_h^2 / (8 rho nu).
    het = runner.read_scene(HERE.parent.parent / "validation" / "het" / "scene.toml")
    l, dP = het["domain"]["lx"], het["boundary"]["left"]["pressure"] - het["boundary"]["right"]["pressure"]
    nu, rho, h, lam = het["fluid"]["nu"], het["fluid"]["rho0"], het["domain"]["h"], het["collision"]["lambda"]
    d_h = 0.2 * l / 3.0
    u = dP / (2.0 * l / 3.0) * d_h * d_h / (8.0 * rho * nu)
    C = 3.0 * nu / ((lam - 0.5) * h)
    pts.append(("HET (hole Poiseuille estimate)", het["collision"]["model"], lam, u / C * math.sqrt(3.0)))
    return pts


# ---------------------------------------------------------------------------------------------
# 2. hard cases
def refused(raw, key):
    """exit 2, one stderr line naming the key, no summary claiming success."""
    return (raw.rc == 2 and raw.nlines == 1 and f"'{key}'" in raw.line
            and (raw.summary is None or raw.summary.get("status") != "ok"))


def hard_cases(args, mode):
    rows, rt = [], []
    w = args.work / "hard"
    # --- Zou-He pressure ratios ------------------------------------------------------------------
    zh = runner.read_scene(ZH)
    h, nu, lam = zh["domain"]["h"], zh["fluid"]["nu"], zh["collision"]["lambda"]
    C = 3.0 * nu / ((lam - 0.5) * h)
    rc2 = zh["fluid"]["rho0"] * C * C / 3.0
    Lc = zh["domain"]["lx"] - h                      # between the two Zou-He node columns
    H = zh["domain"]["ly"]
    zh_rows = []
    for ratio in ZH_RATIOS[mode]:
        pin = rc2 * (ratio - 1.0)
        raw = run_raw(args.lbde, ZH, w / f"zh_{ratio}", {"boundary.left.pressure": pin, "fluid.pressure": pin,
                                                         "fluid.pressure_gradient": [-pin / Lc, 0.0]})
        r = {"ratio": ratio, "raw": raw, "flux_ratio": float("nan"), "spread": float("nan"), "umax_C": float("nan")}
        if raw.rc == 0:
            f = fields(raw)
            q = (f.rho * f.ux).sum(axis=0) * h
            q_ref = H ** 3 * pin / (12.0 * nu * Lc)    # q = -(H^3/(12 nu)) dp/dx, p = c_s^2 rho: linear in rho
            r.update(flux_ratio=float(q.mean() / q_ref), spread=float((q.max() - q.min()) / q.mean()),
                     umax_C=float(np.abs(f.ux).max() / C), rho_in=float(f.rho[:, 0].mean() / zh["fluid"]["rho0"]))
        checked = ratio <= ZH_CHECKED_RATIO
        ok = raw.rc == 0 and abs(r["flux_ratio"] - 1.0) <= ZH_FLUX_TOL and r["spread"] <= ZH_SPREAD_TOL
        r["ok"] = ok
        zh_rows.append(r)
        rows.append({"case": f"Zou-He pressure, density ratio {ratio:g}", "expected": "handled (exit 0, flux within "
                     f"{ZH_FLUX_TOL:.0%} of lubrication, uniform within {ZH_SPREAD_TOL:.0%})" if checked else
                     "reported (beyond the thresholded range)", "exit": raw.rc, "checked": checked,
                     "pass": ok if checked else True,
                     "outcome": f"q/q_lub = {r['flux_ratio']:.4f}, spread {r['spread']:.2%}, max u/C = {r['umax_C']:.3f}"
                     if raw.rc == 0 else raw.line[:200]})
    for side_key, sets, label in (
            ("boundary.right.pressure", {"boundary.right.pressure": -1.2 * rc2}, "outlet density 1 - 1.2 <= 0"),
            ("fluid.pressure_gradient", {"fluid.pressure_gradient": [-1.5 * rc2 / Lc, 0.0]},
             "initial field with density <= 0 at the outlet")):
        raw = run_raw(args.lbde, ZH, w / f"zh_absurd_{len(rows)}", sets)
        rows.append({"case": f"Zou-He pressure: {label}", "expected": f"refused naming {side_key}", "exit": raw.rc,
                     "checked": True, "pass": refused(raw, side_key), "outcome": raw.line[:300]})
    # --- disks ---------------------------------------------------------------------------------------
    box = runner.read_scene(BOX)
    hb = box["domain"]["h"]
    Cb = 3.0 * box["fluid"]["nu"] / ((box["collision"]["lambda"] - 0.5) * hb)
    r0 = box["particles"][0]["radius"]
    small = {"domain.lx": 25.6e-3, "particles.0.x": 3.2e-3, "run.steps": 300}
    for label, sets, key in (
            ("imposed disk at 0.09 C", {**small, "particles.0.velocity": [0.09 * Cb, 0.0]}, None),
            ("imposed disk at 0.11 C", {**small, "particles.0.velocity": [0.11 * Cb, 0.0]}, "particles.0.velocity"),
            ("free disk starting at 0.2 C", {**small, "particles.0.motion": "free",
                                             "particles.0.velocity": [0.2 * Cb, 0.0]}, "particles.0.velocity"),
            ("imposed spin, surface speed 0.16 C", {"particles.0.omega": 0.16 * Cb / r0}, "particles.0.omega"),
            ("disk 4 nodes across", {"particles.0.radius": 2.0 * hb, "run.steps": 50}, None),
            ("disk 3 nodes across", {"particles.0.radius": 1.5 * hb}, "particles.0.radius"),
            ("disk 0.8 node across (covered no node before this check)", {"particles.0.radius": 0.4 * hb},
             "particles.0.radius"),
            ("disk 5 nodes across with coupling.radius_factor 0.6 (3 nodes)",
             {"particles.0.radius": 2.5 * hb, "coupling.radius_factor": 0.6}, "particles.0.radius"),
            ("coupled DE step above the critical one (coupling.substeps = 1, stiff contact)",
             {"coupling.substeps": 1, "dem.kn_over_d": 1e9, "particles.0.motion": "free"}, "coupling.substeps"),
            ("disk centre outside the domain", {"particles.0.x": 7.0e-3}, "particles.0.x")):
        raw = run_raw(args.lbde, BOX, w / f"box_{len(rows)}", sets)
        ok = raw.rc == 0 and raw.summary is not None and raw.summary.get("status") == "ok" if key is None \
            else refused(raw, key)
        rows.append({"case": label, "expected": "runs (exit 0)" if key is None else f"refused naming {key}",
                     "exit": raw.rc, "checked": True, "pass": ok, "outcome": raw.line[:300] or "ran to the end"})
    # --- DEM-only: DE step and overlaps -----------------------------------------------------------------
    pair = runner.read_scene(PAIR)
    rp = pair["particles"][0]["radius"]
    x0 = pair["particles"][0]["x"]
    probe = run_raw(args.lbde, PAIR, w / "pair_probe", {"run.steps": 0})
    dt_crit = probe.summary["dem"]["dt_crit"] if probe.summary else float("nan")
    for label, sets, key in (
            ("DEM-only dt = 1.01 dt_crit", {"dem.dt": 1.01 * dt_crit}, "dem.dt"),
            ("disk-disk overlap 4 % of r", {"particles.1.x": x0 + 2 * rp - 0.04 * rp}, None),
            ("disk-disk overlap 12.5 % of r", {"particles.1.x": x0 + 2 * rp - 0.125 * rp}, "particles.1.x"),
            ("disk-disk overlap 75 % of r (was: exit 3 at step 0)", {"particles.1.x": x0 + 2 * rp - 0.75 * rp},
             "particles.1.x"),
            ("disk-wall overlap 10 % of r", {"particles.0.y": 0.9 * rp}, "particles.0.x")):
        raw = run_raw(args.lbde, PAIR, w / f"pair_{len(rows)}", sets)
        ok = raw.rc == 0 if key is None else refused(raw, key)
        rows.append({"case": label, "expected": "runs (exit 0)" if key is None else f"refused naming {key}",
                     "exit": raw.rc, "checked": True, "pass": ok, "outcome": raw.line[:300] or "ran to the end"})
    # --- run-time cases: stopped by the run-time scan (sim/run_loop.cpp check_disks) ---------------------
    def stopped(raw, *words):
        """exit 3, status diverged, the failure naming disk 0 and the given words."""
        div = (raw.summary or {}).get("divergence") or {}
        text = raw.stderr + json.dumps(raw.summary or {})
        return raw.rc == 3 and (raw.summary or {}).get("status") == "diverged" and "disk 0" in text \
            and all(wd in text for wd in words), div
    # a disk leaving the periodic box at 0.09 C: 500 steps x 0.009 m/s x 1 ms = 4.5 mm from x = 3.2 mm
    raw = run_raw(args.lbde, BOX, w / "leave", {"particles.0.velocity": [0.09 * Cb, 0.0]})
    ok, _ = stopped(raw, "left the lattice")
    rows.append({"case": "imposed disk crossing the periodic side x = lx (0.09 C)",
                 "expected": "stopped at run time (exit 3, diverged) naming disk 0: left the lattice",
                 "exit": raw.rc, "checked": True, "pass": ok, "outcome": raw.line[:300] or "ran to the end"})
    raw = run_raw(args.lbde, BOX, w / "accel", {"particles.0.motion": "free", "dem.gravity": [0.0, -0.5],
                                                  "domain.ly": 25.6e-3, "particles.0.y": 20e-3,
                                                  "particles.0.density": 20000.0, "run.steps": 1000})
    ok, _ = stopped(raw, "surface speed", "0.5 C")
    ds = (raw.summary or {}).get("disk_speed") or {}
    ok = ok and "warning" in raw.stderr and ds.get("first_above_limit_disk") == 0 and ds.get("first_above_limit_step", -1) > 0
    rows.append({"case": "free heavy disk accelerated by gravity (0.5 m/s^2) through 0.1 C",
                 "expected": "warned once at 0.1 C (stderr, summary.json disk_speed), stopped at 0.5 C (exit 3, "
                             "diverged) naming disk 0",
                 "exit": raw.rc, "checked": True, "pass": ok, "outcome": raw.line[:300] or "ran to the end"})
    return rows, rt, zh_rows


# ---------------------------------------------------------------------------------------------
# 3. divergence-scan cost
def divergence_cost(args, mode):
    out = []
    for label, scene, sets, unsets in (
            ("channel (poiseuille.toml, 128 x 256 nodes, 2000 steps)", POIS,
             {"domain.ny": 256, "run.steps": 2000, "output.fields_csv": False, "output.monitor_every": 0},
             ("run.steady_tol", "run.check_every", "run.max_steps")),
            ("coupled (disk_drag.toml, D/h = 20, 440 x 82 nodes, 1000 steps)", DISK,
             {"domain.nx": 440, "run.steps": 1000, "output.forces_every": 0, "output.monitor_every": 0,
              "output.fields_csv": False}, ("run.time",))):
        best = {1: float("inf"), NEVER: float("inf")}
        step_t = float("inf")
        steps = sets["run.steps"]
        for rep in range(REPS[mode]):
            for every in (1, NEVER):                     # interleaved: drifts of the machine hit both alike
                raw = run_raw(args.lbde, scene, args.work / "divcost" / f"{scene.stem}_{every}",
                              {**sets, "run.divergence_every": every}, unsets=unsets)
                if raw.rc != 0:
                    raise RuntimeError(f"divergence-cost run failed: {raw.line}")
                best[every] = min(best[every], raw.summary["wall_time_s"])
                if every == NEVER:
                    step_t = min(step_t, raw.summary["step_time_s"] / raw.summary["steps"])
        scan = max(best[1] - best[NEVER], 0.0) / steps   # s per scan (the run with every = 1 has 2000 more)
        out.append({"scene": label, "wall_every1_s": best[1], "wall_never_s": best[NEVER], "step_s": step_t,
                    "scan_s": scan, "pct_every_step": 100.0 * scan / step_t,
                    "pct_default": 100.0 * scan / (200.0 * step_t)})
    return out


# ---------------------------------------------------------------------------------------------
def heatmap(ax, cells, lams, machs, title, value_key=None, label_re=False):
    import matplotlib.colors as mcolors
    grid = np.full((len(machs), len(lams)), np.nan)
    for i, lam in enumerate(lams):
        for j, ma in enumerate(machs):
            c = cells[(lam, ma)]
            if c["stable"]:
                grid[j, i] = np.log10(max(c[value_key], 1e-8)) if value_key else 1.0
    if value_key:
        im = ax.imshow(grid, origin="lower", cmap="viridis", aspect="auto", vmin=-4, vmax=0)
    else:
        im = ax.imshow(grid, origin="lower", cmap=mcolors.ListedColormap(["#8fd694"]), aspect="auto")
    for i, lam in enumerate(lams):
        for j, ma in enumerate(machs):
            c = cells[(lam, ma)]
            txt = ("" if c["stable"] else "X\n") + (f"Re {c['Re']:.2g}" if label_re else
                                                     (f"{c['error']:.1e}" if c["stable"] else f"exit {c['exit']}"))
            ax.text(i, j, txt, ha="center", va="center", fontsize=6, color="k" if c["stable"] else "#b00020")
            if not c["stable"]:
                ax.add_patch(figures.plt.Rectangle((i - 0.5, j - 0.5), 1, 1, color="#f4b6b6", zorder=0))
    ax.set_xticks(range(len(lams)))
    ax.set_xticklabels([f"{l:g}" for l in lams], rotation=45, fontsize=7)
    ax.set_yticks(range(len(machs)))
    ax.set_yticklabels([f"{m:g}" for m in machs], fontsize=7)
    ax.set_xlabel("lambda (relaxation time) [-]")
    ax.set_ylabel("Ma = u_max / c_s [-]")
    ax.set_title(title, fontsize=9)
    ax.set_facecolor("#f4b6b6")
    return im


def overlay_points(ax, pts, lams, machs, model):
    """Operating points on the index axes (log-linear interpolation between grid columns/rows)."""
    def pos(v, grid):
        g = np.log(np.asarray(grid, dtype=float) - (0.5 if grid is lams else 0.0))
        x = math.log(v - (0.5 if grid is lams else 0.0))
        return float(np.interp(x, g, np.arange(len(grid))))
    for k, (label, m, lam, ma) in enumerate(pts):
        if m != model:
            continue
        ax.plot(pos(lam, lams), pos(max(ma, machs[0]), machs), "w*", ms=7, mec="k", mew=0.5)


def body(args):
    mode = args.mode
    lams, machs = LAMBDAS[mode], MACHS[mode]
    shear_scene, disk_scene = runner.read_scene(SHEAR), runner.read_scene(DISK)
    maps = {}
    for model, _ in OPS:
        maps[("shear", model)] = {(l, m): shear_cell(args, model, l, m, shear_scene) for l in lams for m in machs}
        maps[("disk", model)] = {(l, m): disk_cell(args, model, l, m, disk_scene, DISK_STEPS[mode])
                                 for l in lams for m in machs}
    regions = {k: safe_region(v, lams, machs) for k, v in maps.items()}
    pts = operating_points(args.lbde)
    checks = []
    for label, model, lam, ma in pts:
        lg, mg = bracket(lam, ma, lams, machs)
        ok = {}
        for scene_name in ("shear", "disk"):
            for op in {model, "bgk"} if model == "trt" else {model}:
                ok[f"{scene_name}/{op}"] = (lg is not None and mg is not None
                                            and maps[(scene_name, op)][(lg, mg)]["stable"])
        checks.append({"point": label, "model": model, "lambda": lam, "Ma": ma, "cell": (lg, mg),
                       "stable": all(ok.values()), "detail": ok})
    hard, runtime, zh_rows = hard_cases(args, mode)
    cost = divergence_cost(args, mode)

    # ---- thresholds --------------------------------------------------------------------------------
    thr = [th.equal_to("project operating points whose harder corner cell (next smaller grid lambda, next larger "
                       "grid Ma) is stable in both maps", sum(c["stable"] for c in checks), len(checks))]
    corner = [c for k, v in maps.items() if k[0] == "shear" for (l, m), c in v.items()
              if l >= SHEAR_ERR_CORNER[0] and m <= SHEAR_ERR_CORNER[1]]
    thr.append(th.at_most(f"shear wave: max RMS error / A after one e-folding over lambda >= {SHEAR_ERR_CORNER[0]}, Ma <= "
                          f"{SHEAR_ERR_CORNER[1]} (both operators; unstable = nan = fail)",
                          max(c["error"] for c in corner), SHEAR_ERR_LIMIT))
    thr.append(th.equal_to(f"shear wave: stable cells in that corner", sum(c["stable"] for c in corner),
                           len(corner)))
    n_unstable = sum(not c["stable"] for v in maps.values() for c in v.values())
    thr.append(th.at_least("map cells found unstable (the maps reach the edge of the stable region; the detection "
                           "is exercised)", n_unstable, 1))
    bad_exit = sum(c["exit"] not in (0, 3) for v in maps.values() for c in v.values())
    thr.append(th.equal_to("map runs ending other than exit 0 (completed) or 3 (diverged, detected)", bad_exit, 0))
    checked = [r for r in hard if r["checked"]]
    thr.append(th.equal_to("hard cases handled or refused as expected", sum(r["pass"] for r in checked), len(checked)))
    for c in cost:
        thr.append(th.at_most(f"divergence scan at run.divergence_every = 200, % of a step: {c['scene']}",
                              c["pct_default"], DIV_COST_LIMIT))

    # ---- tables --------------------------------------------------------------------------------------
    variants = []
    for (scene_name, model), cells in maps.items():
        n = shear_scene["domain"]["ny"] if scene_name == "shear" else DISK_N
        rows = []
        for (l, m), c in cells.items():
            extra = {"lambda": l, "Ma": m, "Re": c["Re"], "stable": c["stable"], "exit": c["exit"]}
            if scene_name == "shear":
                extra.update(max_dev_over_A=c.get("max_dev_over_A"), error_step=c.get("error_step"), max_drho=c.get("max_drho"))
            else:
                extra.update(peak_over_inflow=c.get("peak_over_inflow"), C_D=c.get("C_D"))
            summ = c["run"].summary if c["run"].summary and "steps" in c["run"].summary else None
            rows.append(report.make_row(n, c["error"], None, type("R", (), {"summary": summ})() if summ else None,
                                        **extra))
        label = dict(OPS)[model]
        variants.append({"name": f"map {'(a) advected shear wave, N = L/h' if scene_name == 'shear' else '(b) disk drag, N = D/h'}"
                                 f", {label} (error = RMS(u - u_analytic)/U for (a), nan for (b))", "rows": rows})
    variants.append({"name": "operating points of the project (N column unused: 0; error = 0 if inside the safe "
                             "region, 1 if not)",
                     "rows": [report.make_row(0, 0.0 if c["stable"] else 1.0, None, None, point=c["point"],
                                              model=c["model"], **{"lambda": c["lambda"]}, Ma=c["Ma"],
                                              grid_cell=f"lambda {c['cell'][0]}, Ma {c['cell'][1]}",
                                              maps=", ".join(f"{k}: {'stable' if v else 'UNSTABLE'}"
                                                             for k, v in c["detail"].items())) for c in checks]})
    variants.append({"name": "hard cases (N column = exit status; error = 0 if as expected, else 1)",
                     "rows": [report.make_row(r["exit"], 0.0 if r["pass"] else 1.0, None, None, hard_case=r["case"],
                                              expected=r["expected"], outcome=r["outcome"]) for r in hard]})
    if runtime:
        variants.append({"name": "run-time cases without a check in lbde (recorded, not judged; N = exit status)",
                         "rows": [report.make_row(r["exit"], float("nan"), None, None, run_time_case=r["case"],
                                                  outcome=r["outcome"]) for r in runtime]})
    variants.append({"name": "divergence-scan cost (best of %d; N column unused)" % REPS[mode],
                     "rows": [report.make_row(0, float("nan"), None, None, scene=c["scene"],
                                              wall_every_step_s=c["wall_every1_s"], wall_never_s=c["wall_never_s"],
                                              step_s=c["step_s"], scan_s=c["scan_s"],
                                              pct_of_step_every_step=c["pct_every_step"],
                                              pct_of_step_default_200=c["pct_default"]) for c in cost]})

    # ---- figures -------------------------------------------------------------------------------------
    pngs, figs = {}, []
    for scene_name, cap in (("shear", "advected shear wave (32 x 32 nodes, %d steps)" % SHEAR_STEPS),
                            ("disk", "Schaefer-Turek disk, D/h = %d (%d steps)" % (DISK_N, DISK_STEPS[mode]))):
        fig, axes = figures.plt.subplots(1, 2, figsize=(12.5, 4.8))
        for ax, (model, label) in zip(axes, OPS):
            im = heatmap(ax, maps[(scene_name, model)], lams, machs, f"{label}: {cap}",
                         value_key="error" if scene_name == "shear" else None, label_re=scene_name == "disk")
            overlay_points(ax, pts, lams, machs, model)
        if scene_name == "shear":
            fig.colorbar(im, ax=axes, label="log10(RMS error / A after one e-folding) [-]", shrink=0.85)
        name = f"map_{scene_name}.png"
        pngs[name] = figures.png_bytes(fig)
        figs.append({"file": name, "caption": (
            f"Stability map, {cap}: lambda (x, log-spaced in lambda - 1/2) against the lattice Mach number "
            "Ma = u_max/c_s (y). Red cells marked X are unstable (diverged: exit 3, or unbounded: "
            + ("max |u_x - u_analytic| > A or |rho - 1| > 5 %" if scene_name == "shear" else
               "peak speed > 3 x the inflow") + "); " +
            ("colour: log10 of the RMS error against the analytic decay after one e-folding time (at most "
             f"{SHEAR_STEPS} steps), divided by A (numbers in the cells)." if scene_name == "shear" else "the numbers are the Reynolds number U_mean D / nu of the cell.")
            + " White stars: the project's operating points of that operator.")})
    # error against run time (the harness's work-precision figure): shear-wave cells
    series = []
    for model, label in OPS:
        cs_ = sorted((c for c in maps[("shear", model)].values() if c["stable"]), key=lambda c: c["wall"])
        series.append({"label": f"{label} (stable cells)", "wall": [c["wall"] for c in cs_],
                       "error": [c["error"] for c in cs_]})
    fig = figures.work_precision_figure(series, xlabel="wall time of the run [s]",
                                        ylabel="RMS error / A after one e-folding [-]")
    pngs["error_vs_time.png"] = figures.png_bytes(fig)
    figs.append({"file": "error_vs_time.png", "caption": "Error against run time: RMS error / A of every stable cell "
                 "of the shear-wave map against its wall time (fixed 8000 steps of 32 x 32 nodes, so the run "
                 "time is nearly constant; the spread is the error's dependence on lambda and Ma)."})
    fig, ax = figures.plt.subplots(figsize=(6.4, 4.4))
    good = [r for r in zh_rows if np.isfinite(r["flux_ratio"])]
    ax.plot([r["ratio"] for r in good], [r["flux_ratio"] for r in good], "o-", label="mean mass flux / lubrication")
    ax.plot([r["ratio"] for r in good], [1.0 + r["spread"] for r in good], "s--", mfc="none",
            label="1 + (max - min)/mean of the column flux")
    ax.axhspan(1 - ZH_FLUX_TOL, 1 + ZH_FLUX_TOL, color="0.9", label=f"+/- {ZH_FLUX_TOL:.0%} band")
    ax.set_xlabel("density ratio rho_in / rho_out [-]")
    ax.set_ylabel("ratio [-]")
    ax.set_title("Zou-He pressure channel (BGK, lambda = 1.1, H = 8 h, L = 256 h)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    pngs["zouhe_ratio.png"] = figures.png_bytes(fig)
    figs.append({"file": "zouhe_ratio.png", "caption": "Zou-He pressure sides at large density ratios: steady mass "
                 "flux sum_j rho u_x h over each column, mean over the columns divided by the lubrication flux "
                 "H^3 (p_in - p_out) / (12 nu L) (constant kinematic viscosity: linear in the density drop), and the "
                 "non-uniformity of the column flux along x."})
    fig, ax = figures.plt.subplots(figsize=(6.4, 3.6))
    names = [c["scene"].split(" (")[0] for c in cost]
    x = np.arange(len(cost))
    ax.bar(x - 0.2, [c["pct_every_step"] for c in cost], 0.4, label="scan every step")
    ax.bar(x + 0.2, [c["pct_default"] for c in cost], 0.4, label="default cadence (every 200 steps)")
    ax.axhline(DIV_COST_LIMIT, color="r", ls=":", label=f"criterion {DIV_COST_LIMIT:g} %")
    ax.set_xticks(x)
    ax.set_xticklabels(names)
    ax.set_yscale("log")
    ax.set_ylabel("scan cost [% of one step]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    pngs["divergence_cost.png"] = figures.png_bytes(fig)
    figs.append({"file": "divergence_cost.png", "caption": "Cost of the run-time divergence scan as a percentage of "
                 "one step: (wall time with run.divergence_every = 1 minus wall time with 10^9) / steps, divided by "
                 "the step time; best of the repetitions, single thread."})

    # ---- notes ---------------------------------------------------------------------------------------
    def region_text(key):
        reg = regions[key]
        parts = [f"lambda {l:g}: Ma <= {m:g}" if m is not None else f"lambda {l:g}: none" for l, m in reg.items()]
        return "; ".join(parts)
    notes = [
        "Safe regions (for each lambda, every Ma up to the stated one is stable): "
        + " | ".join(f"{'shear wave' if k[0] == 'shear' else 'disk'} {dict(OPS)[k[1]]}: {region_text(k)}"
                     for k in maps),
        "Shear-wave initial condition: fluid.velocity_wave = [A, 0] adds u_x = A sin(2 pi y / ly) to the uniform "
        "fluid.velocity = [0, U0]; the populations start at equilibrium (no non-equilibrium part), which costs an "
        "initial layer of a few steps, small against the e-folding time at which the error is taken.",
        "collision.lambda has no default: every scene must give it (scene_loader.cpp: required). The operating points "
        "checked are those of every verification scene with a fluid (lbde info: its u_ref estimate, times sqrt(3) "
        "for Ma = u/c_s), disk_drag at N = 40 and 80 (lambda 0.6, 0.7, u = 0.025) and the HET at lambda = 1.1. For "
        "the HET, lbde info's estimate (an empty channel of height ly: u/C = 0.83, Ma = 1.44) does not describe the "
        "flow, which goes through the drilled hole; the case uses the Poiseuille estimate of the hole instead "
        "(see the operating-point table).",
        "Hard cases refused before the run by this case's changes to the scene validation "
        "(solver/scene/scene_loader.cpp, dem_scene_loader.cpp): a pressure side or initial pressure with lattice "
        "density <= 0 (was: exit 3 at the first scan); an initial or imposed disk surface speed above 0.1 C (was: "
        "ran silently, diverging near 0.5 C); a disk under 4 nodes across as the fluid sees it (was: ran silently, "
        "and a disk under one node covered no node, zero hydrodynamic force); a disk-disk initial overlap above 5 % "
        "of the smaller radius between disks of which one is free (was: ran, the disks thrown apart, or exit 3 at "
        "step 0 beyond 50 %). Already refused: DE step above the critical one (dem.dt, coupling.substeps), disk-wall "
        "overlap above 5 %, disk centre outside the domain. Zou-He pressure ratios up to 10 are handled (stable, mass "
        "flux within 1.3-2.9 % of lubrication); their limit is the Mach number, which lbde info estimates.",
        "Run-time checks (solver/sim/run_loop.cpp check_disks, at the divergence-scan cadence): a disk whose "
        "centre leaves the lattice (the coupling maps disks inside it only; periodic images are not mapped) or a "
        "disk whose surface speed (|v| + |omega| r) reaches 0.5 C stops the run with exit 3, status diverged, "
        "naming the disk, the quantity and what to change; a disk carried by the flow past 0.1 C (the pre-run "
        "limit of imposed and initial speeds) is warned about once and recorded in summary.json (disk_speed: "
        "the maximum and the first step and disk above 0.1 C), because a free grain in a fast flow (e.g. the "
        "late HET) is a result, not an input error. Both are verified in the hard-case table.",
        "Divergence-scan cost method: each scene is run REPS times with run.divergence_every = 1 and 10^9, "
        "interleaved, single thread; the best (minimum) wall time of each is kept; the scan cost per scan is the "
        "difference over the number of steps, the step cost is the best step_time_s / steps (summary.json, which "
        "excludes the scan). The percentage at the default cadence is scan / (200 step).",
    ]
    params = {"map lambdas": str(lams), "map Mach numbers Ma = u_max/c_s": str(machs),
              "shear wave": f"32 x 32 nodes, doubly periodic, A = {SHEAR_FRACTION} u_max, U0 = sqrt(u_max^2 - A^2), "
                            f"{SHEAR_STEPS} steps, error at one e-folding, seed {SEED_DRHO:g}",
              "disk map": f"D/h = {DISK_N} (220 x 41 nodes), {DISK_STEPS[mode]} steps, simple bounce-back",
              "TRT magic Lambda": 3.0 / 16.0, "Zou-He density ratios": str(ZH_RATIOS[mode]),
              "divergence-cost repetitions": REPS[mode]}
    result = report.make_result(CASE, TITLE, REFERENCE, params, variants, thr, figs, mode)
    return result, pngs, notes


if __name__ == "__main__":
    sys.exit(cli.execute(CASE, TITLE, REFERENCE, body, doc=__doc__, baseline=BASELINE))
