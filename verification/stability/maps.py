"""Study 1 of the stability case: BGK/TRT stability maps over (lambda, Ma).

(a) the advected doubly periodic shear wave (shear_wave.toml), (b) the Schaefer-Turek disk-drag
scene at D/h = DISK_N; the project's operating points must lie in the stable region (the case's
docstring states the physics, the reference and the stability criteria).
"""
from __future__ import annotations

import json
import math
import subprocess

import numpy as np

from harness import budget, figures, report, runner
from harness import thresholds as th

from .common import CS, DISK, HERE, OP_SETS, OPS, SHEAR, fields, run_raw

LAMBDAS = {"gate": [0.501, 0.55, 0.6, 0.8, 1.0, 2.0],
           "full": [0.5001, 0.501, 0.51, 0.55, 0.6, 0.8, 1.0, 1.5, 2.0]}
MACHS = {"gate": [0.01, 0.1, 0.2, 0.4], "full": [0.01, 0.05, 0.1, 0.2, 0.3, 0.4]}  # 0.2: the HET's bound u/C = 0.1 is Ma = 0.17
SHEAR_STEPS = 8000
SHEAR_FRACTION = 0.25      # A / u_max: the wave amplitude; the advection U0 = sqrt(u_max^2 - A^2)
SEED_DRHO = 1e-5           # sawtooth density seed along x
DISK_N = 10                # D / h of the disk map
HET_LAMBDAS_REACHED = (0.55, 0.6)  # lambda+ of the Mach-bounded HET's smallest steps (issue 27)
DISK_STEPS = {"gate": 2000, "full": 3000}

# --- thresholds, next to the reference they check ----------------------------------------------
RHO_BOUND = 0.05           # stable shear cell: |rho - 1| <= 5 % (seed 1e-5, Ma^2 density variations <= 0.16/3... )
DISK_SPEED_BOUND = 3.0     # stable disk cell: peak |u| <= 3 x peak inflow (potential flow past a disk: 2 x)
SHEAR_ERR_LIMIT = 0.02     # RMS error / A in the resolved, low-Mach corner (lambda >= 0.8, Ma <= 0.1), after
                           # one e-folding: O((k h)^2) = 4e-2/12 lattice viscosity error plus O(Ma^2) terms
SHEAR_ERR_CORNER = (0.8, 0.1)


# ---------------------------------------------------------------------------------------------
# 1a. the advected shear wave
def analytic_wave(y, t, A, U0, k, nu):
    """u_x of the advected shear wave (exact Navier-Stokes solution)."""
    return A * np.sin(k * (y - U0 * t)) * np.exp(-nu * k * k * t)


def shear_cell(case, model, lam, ma, scene):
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
    sets = {**OP_SETS[model], "collision.lambda": lam, "fluid.velocity": [0.0, U0],
            "fluid.velocity_wave": [A, 0.0], "output.fields_csv_every": e_fold,
            "fluid.pressure": -0.5 * dp, "fluid.pressure_gradient": [dp / scene["domain"]["lx"], 0.0]}
    raw = run_raw(case.lbde, SHEAR, case.work / "shear" / f"{model}_l{lam}_m{ma}", sets)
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
def disk_cell(case, model, lam, ma, scene, steps):
    h = scene["domain"]["lx"] / (22 * DISK_N)
    um = scene["boundary"]["left"]["velocity"][0]
    u_lat = ma * CS
    nu = um * (lam - 0.5) * h / (3.0 * u_lat)   # u_lat = Um dt / h with dt = (lambda - 1/2) h^2 / (3 nu)
    H, D = scene["domain"]["ly"], 2.0 * scene["particles"][0]["radius"]
    u_mean = 2.0 * um / 3.0
    G = 12.0 * scene["fluid"]["rho0"] * nu * u_mean / (H * H)   # Poiseuille pressure gradient
    sets = {"domain.nx": 22 * DISK_N, **OP_SETS[model], "collision.lambda": lam, "fluid.nu": nu,
            "boundary.right.pressure": 0.0, "fluid.pressure": G * scene["domain"]["lx"],
            "fluid.pressure_gradient": [-G, 0.0], "run.steps": steps, "output.forces_every": 100,
            "output.monitor_every": 100}
    raw = run_raw(case.lbde, DISK, case.work / "disk" / f"{model}_l{lam}_m{ma}", sets, unsets=("run.time",))
    cell = {"lambda": lam, "Ma": ma, "exit": raw.rc, "run": raw, "stable": False, "wall": raw.wall,
            "Re": u_mean * D / nu, "error": float("nan")}
    if raw.rc != 0:
        return cell
    ts = runner.read_csv(raw.out / "timeseries.csv")
    peak = float(np.max(ts["max_mach"]))          # lattice |u| / C
    cell["peak_over_inflow"] = peak / u_lat
    hf = runner.read_csv(raw.out / "hydro_forces.csv")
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


def trt_map(lam, magic):
    """The map of a TRT operator: its own Lambda's where the maps have one (3/16, the HET's 0.36); BGK's where
    Lambda = (lambda - 1/2)^2 (TRT is then BGK); else the Lambda = 3/16 map."""
    if abs(magic - OP_SETS["trt_het"]["collision.magic"]) < 1e-9:
        return "trt_het"
    if abs(magic - (lam - 0.5) ** 2) < 1e-9:
        return "bgk"
    return "trt"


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
                part = ln.split(None, 1)[1]            # "bgk, lambda = 1.1" or "trt, lambda = 0.8, magic = 0.09, ..."
                model = part.split(",")[0].strip()
                lam = float(part.split("lambda =")[1].split(",")[0])
                if model == "trt":
                    magic = float(part.split("magic =")[1].split(",")[0])
                    model = trt_map(lam, magic)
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
    col = het["collision"]
    op = trt_map(lam, col.get("magic", 3.0 / 16.0)) if col["model"] == "trt" else col["model"]
    pts.append(("HET at its scene step (hole Poiseuille estimate)", op, lam, u / C * math.sqrt(3.0)))
    # Under run.max_mach the step falls as the hole opens and lambda+ with it, at u/C up to the bound:
    # the lambda+ the issue names as reached (0.55-0.6) at the bound itself.
    bound = het.get("run", {}).get("max_mach")
    if bound:
        for lp in HET_LAMBDAS_REACHED:
            pts.append((f"HET under run.max_mach = {bound:g}: lambda+ = {lp:g}, u/C = {bound:g}", op, lp,
                        bound * math.sqrt(3.0)))
    return pts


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


def predicted_boundary(case, lams):
    """Ma_max(lambda) of the linear stability of the periodic operator about a uniform flow along a
    lattice axis (verification/operator: lbde_operator boundary), for each operator of the maps (OPS)."""
    exe = runner.tool_path(case.lbde, "lbde_operator", "LBDE_OPERATOR")  # as the operator case finds it
    out = {}
    for model, _ in OPS:
        sets = OP_SETS[model]
        extra = ["--magic", repr(sets["collision.magic"])] if "collision.magic" in sets else []
        proc = subprocess.run([str(exe), "boundary", "--model", sets["collision.model"], "--lambdas", ",".join(map(repr, lams)),
                               "--thetas", "0", *extra], capture_output=True, text=True, timeout=1800)
        if proc.returncode != 0:
            raise RuntimeError(f"lbde_operator boundary failed: {proc.stderr}")
        out[model] = {r["lambda"]: r["u_max"] / CS for r in json.loads(proc.stdout)["rows"]}
    return out


def overlay_boundary(ax, pred, lams, machs):
    """The predicted boundary Ma_max(lambda) on the index axes (log-linear, clipped to the map)."""
    g = np.log(np.asarray(machs, dtype=float))
    ys = [float(np.interp(math.log(pred[l]), g, np.arange(len(machs)), left=-0.5, right=len(machs) - 0.5))
          for l in lams]
    ax.plot(range(len(lams)), ys, "k--", lw=1.2, label="linear stability boundary (operator case)")
    ax.legend(fontsize=6, loc="upper left")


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


def study(case):
    """Run the maps and the operating points; add their thresholds, tables, figures and notes."""
    mode = case.mode
    lams, machs = LAMBDAS[mode], MACHS[mode]
    shear_scene, disk_scene = runner.read_scene(SHEAR), runner.read_scene(DISK)
    maps = {}
    for model, _ in OPS:
        maps[("shear", model)] = {(l, m): shear_cell(case, model, l, m, shear_scene) for l in lams for m in machs}
        maps[("disk", model)] = {(l, m): disk_cell(case, model, l, m, disk_scene, DISK_STEPS[mode])
                                 for l in lams for m in machs}
    regions = {k: safe_region(v, lams, machs) for k, v in maps.items()}
    pred = predicted_boundary(case, lams)
    # where the measured shear map and the linear prediction part: the cell's uniform flow
    # U0 = sqrt(1 - SHEAR_FRACTION^2) u_max against the boundary of a uniform flow
    differ = []
    for model, _ in OPS:
        for (l, m), c in maps[("shear", model)].items():
            lin_stable = m * math.sqrt(1 - SHEAR_FRACTION ** 2) <= pred[model][l]
            if lin_stable != c["stable"]:
                differ.append(f"{model} lambda {l:g} Ma {m:g}: measured {'stable' if c['stable'] else 'unstable'}, "
                              f"linear {'stable' if lin_stable else 'unstable'}")
    pts = operating_points(case.lbde)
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
    thr = case.thresholds
    thr.append(th.equal_to("project operating points whose harder corner cell (next smaller grid lambda, next larger "
                       "grid Ma) is stable in both maps", sum(c["stable"] for c in checks), len(checks)))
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
    variants = case.variants
    # error budget (harness/budget.py): the judged corner error (transient: no iteration) against the analytic wave,
    # its round-off floor from the worst corner cell repeated with Ma (so A and U0) x (1 + eps); the stability
    # verdicts and counts are outcomes, not errors
    eps, bud = budget.ROUNDOFF_PERTURBATION, budget.Budget()
    model_w, lam_w, ma_w, cell_w = max(((mdl, l, m, c) for (sn, mdl), v in maps.items() if sn == "shear"
                                        for (l, m), c in v.items() if l >= SHEAR_ERR_CORNER[0] and m <= SHEAR_ERR_CORNER[1]),
                                       key=lambda x: x[3]["error"])
    ro_cell = shear_cell(case, model_w, lam_w, ma_w * (1.0 + eps), shear_scene)
    bud.add(f"shear wave: max RMS error / A in the corner (worst: {dict(OPS)[model_w]}, lambda = {lam_w}, Ma = {ma_w})",
            shear_scene["domain"]["ny"], cell_w["error"], cell_w["error"], "analytic advected shear wave", None,
            abs(ro_cell["error"] - cell_w["error"]))
    thr.append(bud.roundoff_threshold())
    variants.append(bud.variant(roundoff=f"|error - error of the worst cell run with Ma x (1 + {eps:g})|; the map "
                                         "verdicts, hard cases and counts are outcomes (no error budget); the "
                                         "divergence-scan cost is a timing"))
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
    for scene_name, cap in (("shear", "advected shear wave (32 x 32 nodes, %d steps)" % SHEAR_STEPS),
                            ("disk", "Schaefer-Turek disk, D/h = %d (%d steps)" % (DISK_N, DISK_STEPS[mode]))):
        fig, axes = figures.plt.subplots(1, len(OPS), figsize=(6.25 * len(OPS), 4.8))
        for ax, (model, label) in zip(axes, OPS):
            im = heatmap(ax, maps[(scene_name, model)], lams, machs, f"{label}: {cap}",
                         value_key="error" if scene_name == "shear" else None, label_re=scene_name == "disk")
            overlay_points(ax, pts, lams, machs, model)
            if scene_name == "shear":
                overlay_boundary(ax, pred[model], lams, machs)
        if scene_name == "shear":
            fig.colorbar(im, ax=axes, label="log10(RMS error / A after one e-folding) [-]", shrink=0.85)
        name = f"map_{scene_name}.png"
        case.add_figure(name, fig,
                        (
            f"Stability map, {cap}: lambda (x, log-spaced in lambda - 1/2) against the lattice Mach number "
            "Ma = u_max/c_s (y). Red cells marked X are unstable (diverged: exit 3, or unbounded: "
            + ("max |u_x - u_analytic| > A or |rho - 1| > 5 %" if scene_name == "shear" else
               "peak speed > 3 x the inflow") + "); " +
            ("colour: log10 of the RMS error against the analytic decay after one e-folding time (at most "
             f"{SHEAR_STEPS} steps), divided by A (numbers in the cells)." if scene_name == "shear" else "the numbers are the Reynolds number U_mean D / nu of the cell.")
            + " White stars: the project's operating points of that operator."
            + (" Dashed: the linear stability boundary Ma_max(lambda) of the periodic operator about a uniform "
               "flow along a lattice axis (verification/operator)." if scene_name == "shear" else "")))
    # error against run time (the harness's work-precision figure): shear-wave cells
    series = []
    for model, label in OPS:
        cs_ = sorted((c for c in maps[("shear", model)].values() if c["stable"]), key=lambda c: c["wall"])
        series.append({"label": f"{label} (stable cells)", "wall": [c["wall"] for c in cs_],
                       "error": [c["error"] for c in cs_]})
    fig = figures.work_precision_figure(series, xlabel="wall time of the run [s]",
                                        ylabel="RMS error / A after one e-folding [-]")
    case.add_figure("error_vs_time.png", fig,
                    "Error against run time: RMS error / A of every stable cell "
                 "of the shear-wave map against its wall time (fixed 8000 steps of 32 x 32 nodes, so the run "
                 "time is nearly constant; the spread is the error's dependence on lambda and Ma).")

    def region_text(key):
        reg = regions[key]
        parts = [f"lambda {l:g}: Ma <= {m:g}" if m is not None else f"lambda {l:g}: none" for l, m in reg.items()]
        return "; ".join(parts)
    case.notes += [
        "Linear prediction (verification/operator, lbde_operator boundary, theta = 0) Ma_max(lambda): "
        + " | ".join(f"{dict(OPS)[m]}: " + ", ".join(f"{l:g}: {v:.3f}" for l, v in pred[m].items()) for m, _ in OPS)
        + ". Shear-map cells where the measurement and the linear prediction for the cell's uniform flow U0 "
        "differ: " + ("; ".join(differ) if differ else "none") + " (the wave's own amplitude, nonlinear "
        "growth and the finite run make a linearly unstable cell with a small growth rate look stable).",
        "Safe regions (for each lambda, every Ma up to the stated one is stable): "
        + " | ".join(f"{'shear wave' if k[0] == 'shear' else 'disk'} {dict(OPS)[k[1]]}: {region_text(k)}"
                     for k in maps),
        "Shear-wave initial condition: fluid.velocity_wave = [A, 0] adds u_x = A sin(2 pi y / ly) to the uniform "
        "fluid.velocity = [0, U0]; the populations start at equilibrium (no non-equilibrium part), which costs an "
        "initial layer of a few steps, small against the e-folding time at which the error is taken.",
        "collision.lambda has no default: every scene must give it (scene_loader.cpp: required). The operating points "
        "checked are those of every verification scene with a fluid (lbde info: its u_ref estimate, times sqrt(3) "
        "for Ma = u/c_s), disk_drag at N = 40 and 80 (lambda 0.6, 0.7, u = 0.025) and the HET at lambda = 1.1, and the HET under its "
        "Mach bound run.max_mach = 0.1 at the smallest steps it reaches (lambda+ = 0.55 and 0.6 at u/C = 0.1, Ma = "
        "0.17: the harder corner is the Ma = 0.2 row) in the map of its own operator (TRT, Lambda = 0.36). For "
        "the HET, lbde info's estimate (an empty channel of height ly: u/C = 0.83, Ma = 1.44) does not describe the "
        "flow, which goes through the drilled hole; the case uses the Poiseuille estimate of the hole instead "
        "(see the operating-point table).",
    ]
    case.parameters.update({
    "map lambdas": str(lams), "map Mach numbers Ma = u_max/c_s": str(machs),
              "shear wave": f"32 x 32 nodes, doubly periodic, A = {SHEAR_FRACTION} u_max, U0 = sqrt(u_max^2 - A^2), "
                            f"{SHEAR_STEPS} steps, error at one e-folding, seed {SEED_DRHO:g}",
              "disk map": f"D/h = {DISK_N} (220 x 41 nodes), {DISK_STEPS[mode]} steps, simple bounce-back",
              "TRT magic Lambda": "3/16 (TRT); 0.36 (TRT, the HET's: (1.1 - 1/2)^2)",
    })
