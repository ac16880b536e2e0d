#!/usr/bin/python3
"""The solver's discrete LB operator: Fourier symbol, dispersion, linear stability, exact steady states.

What is analysed
    lbde_operator (operator/*.cpp, Eigen) builds the solver's own one-step operator: it loads a
    state into an lb::Fluid (save_state / load_state), calls lb::Fluid::step() - the collide-stream
    sweep, the boundary operators and the Guo forcing that `lbde run` steps - and reads the
    populations back. Columns of the Jacobian J = dS/df about a uniform state (rho0, u0) come from
    unit perturbations by central differences with Richardson extrapolation (truncation O(h^4),
    h = 2e-4). The reference symbol is written from the equations alone, with its own velocity and
    weight tables (operator/lattice_symbol.cpp).

Checks (lattice units; thresholds are the named constants below)
    (a) Periodic N x N lattice (Sterling & Chen, J. Comput. Phys. 123, 196 (1996); Lallemand & Luo,
        Phys. Rev. E 61, 6546 (2000)): J is block circulant, and its Fourier blocks equal
        A(k) = diag(exp(-i k.e_q)) C(rho0, u0) at k = 2 pi m / N entry by entry (BLOCK_LIMIT: the
        differencing error of J, measured 3e-13); the eigenvalues of J equal the union of those of
        A(k) (EIG_LIMIT: a defective eigenvalue moves by the square root of the block error, so the
        limit is sqrt(BLOCK_LIMIT)); the in-place (AA) and two-lattice storages give the same J bit
        for bit. Mutated symbols (a weight moved by 1e-3, TRT parity swapped, streaming reversed) must
        differ by more than MUTANT_MIN: the comparison tells a wrong weight, parity or offset apart.
    (b) Dispersion: the shear mode's nu_eff(k) = -Re ln z / k^2 and the sound modes' speed
        |Im ln z| / k and damping -Re ln z / k^2 from the solver's symbol, k = 2 pi / N along x, against
        nu = (lambda - 1/2)/3, c_s = 1/sqrt(3) and the D2Q9 longitudinal damping nu (BGK stress
        rho nu (grad u + grad u^T), bulk viscosity included; Lallemand & Luo 2000): the relative
        deviation at the smallest k below DISP_LIMIT and its LSQ order in k over N = 64..256 within
        DISP_ORDER (the asymptotic range: at lambda = 0.55 the k^2 coefficient of the sound damping is
        8e-4, so k^4 competes with it up to N = 32).
    (c) A shear wave started on the solver's eigenvector, stepped by lb::Fluid: its Fourier
        coefficient follows a z^n v with a relative deviation <= a^2 (the nonlinear terms,
        the issue's bound) and <= SHEAR_ZN_LIMIT; the continuum exp(-nu k^2 t) is shown beside it.
    (d) Linear stability: max_k |z| (a 48 x 48 scan of the half Brillouin zone, then a compass search
        around the worst points) as a function of |u0| along theta = 0 and 45 degrees; the boundary
        u_max(lambda, Lambda) by a scan (du = 0.02) and bisection (du / 2^14). Checked against the
        solver run from a seeded uniform flow on a 32 x 32 periodic lattice: at 1.3 u_max its
        measured growth per step equals the largest |z| over that lattice's wavevectors within
        GROWTH_LIMIT; at 0.9 u_max it does not grow (<= 1 + STABLE_SLACK).
    (e) Exact discrete steady states: f = S(f) by Newton with Eigen's sparse LU on (I - J) (bordered
        by the mass where S conserves it), for plane Poiseuille flow (periodic x, halfway bounce-back
        walls, Guo force) and a Zou-He channel (velocity inlet, pressure outlet, walls - the top one
        moving - Guo force): fixed-point residual <= FIXED_LIMIT, the time-marched solver within
        MARCH_LIMIT of it. Poiseuille with TRT: the discrete profile is the parabola plus the
        uniform offset (16 Lambda - 3) g / (24 nu) (Ginzburg & d'Humieres, Phys. Rev. E 68, 066614
        (2003)), within OFFSET_LIMIT of u_max; exact at Lambda = 3/16. The largest |z| of J at the
        steady state: the bounded domain's own stability margin (<= 1 + SPECTRUM_SLACK).
        A fixed disk through the coupling's links (simple and Bouzidi bounce-back) in a channel: the
        closed domain's step is homogeneous of degree 1 (f^eq, the Guo source with F = rho g and the
        links scale with rho), so its steady states are rays S(f) = z f; Newton solves for (f, z)
        with the mass fixed. z = 1 for simple bounce-back (mass conserved: |z - 1| <= GROWTH_Z_LIMIT);
        Bouzidi's interpolation does not conserve mass and z - 1 is its mass change per step. The
        marched solver's mass growth equals z and its state (scaled to the mass) equals f, and the
        largest |z| of J at that state equals z.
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
from harness import Case, budget, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "The solver's discrete LB operator: Fourier symbol, dispersion, linear stability, exact steady states"

# --- thresholds, next to the reference they check ----------------------------------------
BLOCK_LIMIT = 1e-10          # |A_solver(k) - A(k)| entries: differencing error of J (measured ~3e-13)
EIG_LIMIT = 1e-5             # eigenvalues: sqrt(BLOCK_LIMIT), the shift of a defective eigenvalue
MUTANT_MIN = 1e-4            # a wrong weight (1e-3), parity or streaming offset is seen above this
UNIFORM_LIMIT = 1e-15        # the uniform equilibrium is a fixed point of the step
DISP_LIMIT = 1e-4            # |nu_eff / nu - 1|, |c / c_s - 1|, |Gamma / nu - 1| at k = 2 pi / 256
DISP_ORDER = (1.9, 2.1)      # the deviations are O(k^2) (second-order scheme)
SHEAR_ZN_LIMIT = 1e-10       # shear wave vs a z^n v (relative), below the a^2 bound at every a
GROWTH_LIMIT = 1e-5          # |measured growth per step - predicted max |z|| at 1.3 u_max
STABLE_SLACK = 1e-9          # at 0.9 u_max the perturbation does not grow
FIXED_LIMIT = 1e-15          # max |S(f) - f| of the Newton solution
MARCH_LIMIT = 1e-13          # max |f_marched - f_exact|
OFFSET_LIMIT = 1e-9          # |offset - (16 Lambda - 3) g / (24 nu)| / u_max
SPECTRUM_SLACK = 1e-8        # largest |z| at the steady state <= 1 + this (J by differences, h = 1e-5)
GROWTH_Z_LIMIT = 1e-13       # |marched mass growth per step - z|, |z - 1| where mass is conserved
# Error budget (harness/budget.py): the marched Poiseuille profile's iteration error (|u| <= sum_q |e_q| max|df|,
# sum_q |e_q| = 4 + 4 sqrt(2) for D2Q9) <= 1 % of its discretization error (the discrete offset against the
# parabola); at Lambda = 3/16 (offset 0) a quarter of OFFSET_LIMIT, as poiseuille/case.py does for its exact variants
ITERATION_FLOOR_EXACT = 0.25 * OFFSET_LIMIT
SUM_ABS_E = 4.0 + 4.0 * math.sqrt(2.0)

CS = 1.0 / math.sqrt(3.0)
PERIODIC = [  # (label, args)
    ("BGK, lambda = 0.8", {"model": "bgk", "lambda": 0.8}),
    ("TRT, lambda = 0.7, Lambda = 0.1", {"model": "trt", "lambda": 0.7, "magic": 0.1}),
    ("TRT, lambda = 0.55, Lambda = 3/16", {"model": "trt", "lambda": 0.55, "magic": 0.1875}),
]
MUTANTS = [("weight", "weight w_0 -> w_0 - 1e-3, w_1 -> w_1 + 1e-3"), ("parity", "TRT parity swapped"),
           ("stream", "streaming reversed, exp(+i k.e)")]
DISPERSION = [
    ("BGK, lambda = 0.8", {"model": "bgk", "lambda": 0.8}),
    ("BGK, lambda = 0.55", {"model": "bgk", "lambda": 0.55}),
    ("TRT, lambda = 0.6, Lambda = 1/12", {"model": "trt", "lambda": 0.6, "magic": 1.0 / 12}),
]
LAMBDAS = {"gate": [0.51, 0.6, 1.0], "full": [0.505, 0.51, 0.52, 0.55, 0.6, 0.7, 0.8, 1.0, 1.5, 2.0]}
STAB_MODELS = [("BGK", {"model": "bgk"}), ("TRT, Lambda = 3/16", {"model": "trt", "magic": 0.1875}),
               ("TRT, Lambda = 1/4", {"model": "trt", "magic": 0.25})]
STAB_MODELS_GATE = STAB_MODELS[:2]
MAGICS = [1.0 / 12, 0.1875, 0.25, 0.5, 1.0]
PERIODIC_N = {"gate": 8, "full": 12}
STEADY_NY = {"gate": [8], "full": [8, 16]}

BASELINE = bl.Policy(path=HERE / "baseline.json", rows=False,
                     why="Thresholds only: every figure is checked against its reference.")
REFERENCE = {
    "description": "The solver's one-step operator (built from lb::Fluid::step) against its Fourier symbol "
                   "A(k) = diag(exp(-i k.e)) C, the hydrodynamic limits nu, c_s, the solver's own runs "
                   "(shear wave, seeded growth, time-marched steady states) and the TRT bounce-back offset.",
    "source": "Sterling & Chen, J. Comput. Phys. 123, 196 (1996); Lallemand & Luo, Phys. Rev. E 61, 6546 (2000); "
              "Ginzburg & d'Humieres, Phys. Rev. E 68, 066614 (2003); Ginzburg, Verhaeghe & d'Humieres, "
              "Commun. Comput. Phys. 3, 427 (2008)",
}
CASE = Case("operator", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def tool_path(lbde: Path) -> Path:
    return runner.tool_path(lbde, "lbde_operator", "LBDE_OPERATOR")


class Tool:
    def __init__(self, exe):
        self.exe, self.wall = exe, {}

    def __call__(self, cmd, **kw):
        argv = [str(self.exe), cmd]
        for k, v in kw.items():
            argv += [f"--{k.replace('_', '-')}",
                     ",".join(repr(float(x)) for x in v) if isinstance(v, (list, tuple)) else str(v)]
        t0 = time.perf_counter()
        proc = subprocess.run(argv, capture_output=True, text=True, timeout=3600)
        self.wall[cmd] = self.wall.get(cmd, 0.0) + time.perf_counter() - t0
        if proc.returncode != 0:
            raise RuntimeError(f"lbde_operator failed ({proc.returncode}): {' '.join(argv)}\n{proc.stderr}")
        return json.loads(proc.stdout)


def periodic_part(case, tool, thr, variants):
    n = PERIODIC_N[case.mode]
    rows, dumped = [], None
    for label, args in PERIODIC:
        r = tool("periodic", n=n, ux=0.05, uy=0.02, dump=1 if dumped is None else 0, **args)
        dumped = dumped or (label, r)
        rows.append(report.make_row(n, r["symbol_block_error"], None, None, variant=label,
                                    eigenvalue_distance=r["eigenvalue_distance"],
                                    circulant_error=r["circulant_error"],
                                    in_place_vs_two_lattice=r["in_place_vs_two_lattice"],
                                    uniform_state_residual=r["uniform_state_residual"],
                                    spectral_radius=r["spectral_radius_operator"]))
        thr.append(th.at_most(f"(a) {label}, N = {n}: max |A_solver(k) - A(k)| over k and entries",
                              r["symbol_block_error"], BLOCK_LIMIT))
        thr.append(th.at_most(f"(a) {label}, N = {n}: eigenvalues of J vs union of eig A(k) (max distance)",
                              r["eigenvalue_distance"], EIG_LIMIT))
        thr.append(th.equal_to(f"(a) {label}: J block circulant (max deviation)", r["circulant_error"], 0.0))
        thr.append(th.equal_to(f"(a) {label}: in-place (AA) J - two-lattice J (max)", r["in_place_vs_two_lattice"], 0.0))
        thr.append(th.at_most(f"(a) {label}: |S(f_eq) - f_eq| of the uniform state", r["uniform_state_residual"],
                              UNIFORM_LIMIT))
    mrows = []
    for m, desc in MUTANTS:
        r = tool("periodic", n=4, ux=0.05, uy=0.02, mutant=m, **PERIODIC[1][1])
        mrows.append(report.make_row(4, r["symbol_block_error"], None, None, mutant=desc,
                                     eigenvalue_distance=r["eigenvalue_distance"]))
        thr.append(th.at_least(f"(a) mutant symbol ({desc}): block error (must be seen)", r["symbol_block_error"],
                               MUTANT_MIN))
    variants.append({"name": "(a) periodic operator vs Fourier symbol, u0 = (0.05, 0.02) (error: max block error)",
                     "rows": rows})
    variants.append({"name": "(a) mutated symbols against the solver's operator (TRT lambda 0.7, Lambda 0.1; N = 4)",
                     "rows": mrows})
    label, r = dumped
    fig, ax = figures._new(f"(a) Spectrum of the {r['dim']} x {r['dim']} operator, {label}")
    ax.plot(r["eigs_symbol"]["re"], r["eigs_symbol"]["im"], "o", ms=6, mfc="none", label="eig A(k), k = 2 pi m / N")
    ax.plot(r["eigs_operator"]["re"], r["eigs_operator"]["im"], "x", ms=4, label="eig J (solver's step)")
    t = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(t), np.sin(t), "-", color="0.6", lw=0.8, label="|z| = 1")
    ax.set_aspect("equal")
    figures.label_axes(ax, "Re z [-]", "Im z [-]", ax.get_title())
    case.add_figure("spectrum.png", fig, f"(a) Eigenvalues of the solver's one-step operator J on the {n} x {n} "
                    f"periodic lattice ({label}, u0 = (0.05, 0.02)) and of the symbol A(k) at its wavevectors.")


def dispersion_part(case, tool, thr, variants):
    fig, axs = figures.plt.subplots(1, 3, figsize=(13, 4))
    for label, args in DISPERSION:
        d = tool("dispersion", **args)
        ks = np.array([r["k"] for r in d["rows"]])
        dev = {"nu_eff / nu - 1": np.array([r["nu_eff"] / d["nu"] - 1 for r in d["rows"]]),
               "c / c_s - 1": np.array([r["sound_speed"] / d["cs"] - 1 for r in d["rows"]]),
               "Gamma / nu - 1": np.array([r["sound_damping"] / d["nu"] - 1 for r in d["rows"]])}
        rows = [report.make_row(r["N"], abs(dev["nu_eff / nu - 1"][i]), None, None, k=r["k"], nu_eff=r["nu_eff"],
                                sound_speed=r["sound_speed"], sound_damping=r["sound_damping"])
                for i, r in enumerate(d["rows"])]
        variants.append({"name": f"(b) dispersion, {label}, k along x (error: |nu_eff/nu - 1|)", "rows": rows})
        for ax, (name, v) in zip(axs, dev.items()):
            ax.loglog(ks, np.maximum(np.abs(v), 1e-17), "o-", ms=4, mfc="none", label=label)
            i = slice(2, None)  # the LSQ order over N = 64..256, where the k^2 term leads
            order = float(np.polyfit(np.log(ks[i]), np.log(np.abs(v[i]) + 1e-300), 1)[0])
            thr.append(th.at_most(f"(b) {label}: |{name}| at k = 2 pi/{int(d['rows'][-1]['N'])}", abs(v[-1]), DISP_LIMIT))
            thr.append(th.within(f"(b) {label}: LSQ order in k of |{name}|, N = 64..256", order, *DISP_ORDER))
    for ax, name in zip(axs, ["nu_eff / nu - 1", "c / c_s - 1", "Gamma / nu - 1"]):
        figures.label_axes(ax, "k [1/h]", f"|{name}| [-]", f"(b) {name}")
    case.add_figure("dispersion.png", fig, "(b) Relative deviation of the shear viscosity nu_eff(k) = -Re ln z / k^2, "
                    "the sound speed |Im ln z| / k and the sound damping -Re ln z / k^2 of the solver's symbol from "
                    "nu, c_s and nu, against k (log-log): O(k^2) as k -> 0.")


def shear_part(case, tool, thr, variants):
    amps = [0.04, 0.01, 0.001]
    sw = tool("shearwave", model="bgk", **{"lambda": 0.8}, n=32, steps=200, ux=0.05, amplitudes=amps)
    rows = []
    for r in sw["rows"]:
        a = r["amplitude"]
        rows.append(report.make_row(sw["n"], r["max_rel_dev_from_z_n"], None, None, amplitude=a,
                                    dev_from_continuum=r["max_rel_dev_from_exp_nu_k2_t"], nu_measured=r["nu_measured"],
                                    nu_eff=sw["nu_eff"]))
        thr.append(th.at_most(f"(c) shear wave, amplitude {a:g}: max_t |F(t) - a z^t v| / |a z^t v|",
                              r["max_rel_dev_from_z_n"], min(a * a, SHEAR_ZN_LIMIT)))
    variants.append({"name": f"(c) shear wave on the eigenvector, BGK lambda 0.8, N = 32, k = 2 pi/32, u0 = (0.05, 0), "
                             f"200 steps (error: deviation from z^n)", "rows": rows})
    return sw


def stability_part(case, tool, thr, variants):
    lams = LAMBDAS[case.mode]
    models = STAB_MODELS if case.mode == "full" else STAB_MODELS_GATE
    curves = {}
    for label, args in models:
        b = tool("boundary", lambdas=lams, thetas=[0.0, 45.0], **args)
        rows = [report.make_row(r["lambda"], 0.0, None, None, theta_deg=r["theta_deg"], u_max=r["u_max"],
                                Ma_max=r["u_max"] / CS, found=r["found"], z_above=r["z_above"], kx=r["kx"], ky=r["ky"])
                for r in b["rows"]]
        variants.append({"name": f"(d) linear stability boundary, {label} (N column: lambda; error unused)", "rows": rows})
        curves[label] = b["rows"]
    # the solver's own runs next to the prediction, at the smallest lambda along x
    b0 = next(r for r in curves["BGK"] if r["theta_deg"] == 0.0 and r["lambda"] == lams[0])
    rows = []
    for f in (0.9, 1.3):
        m = tool("march", model="bgk", **{"lambda": lams[0]}, n=32, ux=f * b0["u_max"], steps=4000)
        rows.append(report.make_row(32, abs(m["measured_growth_per_step"] - m["predicted_max_abs_z_on_lattice"]),
                                    None, None, u_over_u_max=f, ux=m["ux"], measured=m["measured_growth_per_step"],
                                    predicted=m["predicted_max_abs_z_on_lattice"], steps_run=m["steps"]))
        if f > 1:
            thr.append(th.at_most(f"(d) BGK lambda {lams[0]}, u = 1.3 u_max: |measured growth/step - predicted max |z||",
                                  abs(m["measured_growth_per_step"] - m["predicted_max_abs_z_on_lattice"]), GROWTH_LIMIT))
        else:
            thr.append(th.at_most(f"(d) BGK lambda {lams[0]}, u = 0.9 u_max: measured growth per step",
                                  m["measured_growth_per_step"], 1 + STABLE_SLACK))
    variants.append({"name": "(d) the solver run from a seeded uniform flow, 32 x 32 periodic (error: |measured - predicted|)",
                     "rows": rows})
    fig, ax = figures._new("(d) Linear stability boundary of the periodic operator")
    for k, (label, rs) in enumerate(curves.items()):
        for th_deg, style in ((0.0, "-"), (45.0, "--")):
            pts = [(r["lambda"], r["u_max"] / CS) for r in rs if r["theta_deg"] == th_deg]
            ax.semilogx([p[0] - 0.5 for p in pts], [p[1] for p in pts], figures.MARKERS[k] + style, ms=4, mfc="none",
                        label=f"{label}, u0 at {th_deg:g} deg")
    figures.label_axes(ax, "lambda - 1/2 [-]", "Ma_max = u_max / c_s [-]", ax.get_title())
    case.add_figure("stability_boundary.png", fig, "(d) The largest uniform-flow Mach number |u0|/c_s up to which "
                    "every wavevector has |z| <= 1 + 1e-9, against lambda - 1/2, along x (solid) and the diagonal "
                    "(dashed). Written to stability_boundary.json for the stability case's maps.")
    case.folder.mkdir(parents=True, exist_ok=True)
    (case.folder / "stability_boundary.json").write_text(json.dumps(curves, indent=1))
    return curves


def steady_part(case, tool, thr, variants, bud=None):
    g = 1e-4
    offsets, wp = [], []
    for ny in STEADY_NY[case.mode]:
        rows = []
        for L in MAGICS:
            s = tool("steady", case="poiseuille", ny=ny, model="trt", **{"lambda": 0.8}, magic=L, g=g)
            nu = (0.8 - 0.5) / 3
            y = np.arange(ny) + 0.5
            u = np.array(s["ux"])
            par = g / (2 * nu) * y * (ny - y)  # plane Poiseuille, wall at the half-way link
            umax = g * ny * ny / (8 * nu)
            off = u - par
            pred = (16 * L - 3) * g / (24 * nu)  # TRT halfway bounce-back offset (Ginzburg & d'Humieres 2003)
            dev = float(np.max(np.abs(off - pred)) / umax)
            offsets.append((ny, L, float(off.mean() / (g / nu)), (16 * L - 3) / 24))
            rows.append(report.make_row(ny, dev, None, None, magic=L, offset_over_g_nu=float(off.mean() / (g / nu)),
                                        predicted=(16 * L - 3) / 24, fixed_point_residual=s["fixed_point_residual"],
                                        march_vs_exact=s["march_vs_exact"], spectral_radius=s["spectral_radius"]))
            thr.append(th.at_most(f"(e) Poiseuille TRT Lambda = {L:.6g}, ny = {ny}: max |offset - (16 Lambda - 3) g/(24 nu)| / u_max",
                                  dev, OFFSET_LIMIT))
            if bud is not None:  # the marched profile: discretization (exact discrete offset) and iteration error
                disc = float(np.max(np.abs(off)) / umax)
                exact = abs(16 * L - 3) < 1e-12
                bud.add(f"(e) Poiseuille TRT Lambda = {L:.6g}: max |u - u_parabola| / u_max of the marched solver", ny,
                        disc, 0.0 if exact else disc,
                        "exact: Lambda = 3/16" if exact else "continuum parabola (discrete offset, Newton solution)",
                        SUM_ABS_E * s["march_vs_exact"] / umax, floor=ITERATION_FLOOR_EXACT if exact else 0.0)
            thr.append(th.at_most(f"(e) Poiseuille TRT Lambda = {L:.6g}, ny = {ny}: |S(f) - f| of the Newton solution",
                                  s["fixed_point_residual"], FIXED_LIMIT))
            thr.append(th.at_most(f"(e) Poiseuille TRT Lambda = {L:.6g}, ny = {ny}: |f_marched - f_exact|",
                                  s["march_vs_exact"], MARCH_LIMIT))
            thr.append(th.at_most(f"(e) Poiseuille TRT Lambda = {L:.6g}, ny = {ny}: largest |z| at the steady state",
                                  s["spectral_radius"], 1 + SPECTRUM_SLACK))
        variants.append({"name": f"(e) Poiseuille, periodic x, halfway bounce-back walls, TRT lambda 0.8, g = {g:g}, "
                                 f"ny = {ny} (error: offset deviation / u_max)", "rows": rows})
    rows = []
    for label, args in [("BGK lambda 0.8", {"model": "bgk", "lambda": 0.8}),
                        ("TRT lambda 0.6, Lambda 3/16", {"model": "trt", "lambda": 0.6, "magic": 0.1875})]:
        s = tool("steady", case="zouhe", nx=6, ny=8, g=1e-5, inlet_u=0.02, top_u=0.01, **args)
        rows.append(report.make_row(8, s["march_vs_exact"], None, None, scheme=label,
                                    fixed_point_residual=s["fixed_point_residual"], newton_iterations=len(s["newton_residuals"]),
                                    march_steps=s["march_steps"], spectral_radius=s["spectral_radius"],
                                    second_abs_z=s["second_abs_z"], newton_wall_s=s["newton_wall_s"],
                                    march_wall_s=s["march_wall_s"]))
        wp.append({"label": f"{label}: Newton + sparse LU", "wall": [s["newton_wall_s"]],
                   "error": [max(s["fixed_point_residual"], 1e-17)]})
        wp.append({"label": f"{label}: time marching", "wall": [s["march_wall_s"]],
                   "error": [max(s["march_vs_exact"], 1e-17)]})
        thr.append(th.at_most(f"(e) Zou-He channel, {label}: |S(f) - f| of the Newton solution", s["fixed_point_residual"], FIXED_LIMIT))
        thr.append(th.at_most(f"(e) Zou-He channel, {label}: |f_marched - f_exact|", s["march_vs_exact"], MARCH_LIMIT))
        thr.append(th.at_most(f"(e) Zou-He channel, {label}: largest |z| at the steady state", s["spectral_radius"], 1 + SPECTRUM_SLACK))
    variants.append({"name": "(e) Zou-He channel 6 x 8: velocity inlet 0.02, pressure outlet, walls (top moving 0.01), "
                             "g = 1e-5 (error: |f_marched - f_exact|)", "rows": rows})
    rows = []
    for bb, label in (("simple", "simple bounce-back"), ("bouzidi", "Bouzidi bounce-back")):
        s = tool("steady", case="disk", nx=12, ny=12, g=1e-5, bounce_back=bb, model="trt", **{"lambda": 0.8}, magic=0.1875)
        rows.append(report.make_row(12, s["march_vs_exact"], None, None, scheme=label, growth_factor_z=s["growth_factor_z"],
                                    z_minus_1=s["growth_factor_z"] - 1, march_mass_growth=s["march_mass_growth_per_step"],
                                    fixed_point_residual=s["fixed_point_residual"], spectral_radius=s["spectral_radius"],
                                    second_abs_z=s["second_abs_z"], newton_wall_s=s["newton_wall_s"],
                                    march_wall_s=s["march_wall_s"]))
        thr.append(th.at_most(f"(e) fixed disk ({label}): |S(f) - z f| of the Newton solution", s["fixed_point_residual"], FIXED_LIMIT))
        thr.append(th.at_most(f"(e) fixed disk ({label}): |f_marched (scaled to the mass) - f_exact|", s["march_vs_exact"], MARCH_LIMIT))
        thr.append(th.at_most(f"(e) fixed disk ({label}): |marched mass growth per step - z|",
                              abs(s["march_mass_growth_per_step"] - s["growth_factor_z"]), GROWTH_Z_LIMIT))
        thr.append(th.at_most(f"(e) fixed disk ({label}): |largest |z| of J at the steady ray - z|",
                              abs(s["spectral_radius"] - s["growth_factor_z"]), SPECTRUM_SLACK))
        if bb == "simple":
            thr.append(th.at_most("(e) fixed disk (simple bounce-back): |z - 1| (mass conserved)",
                                  abs(s["growth_factor_z"] - 1), GROWTH_Z_LIMIT))
    variants.append({"name": "(e) fixed disk (radius 2.64, off the node symmetry) in a 12 x 12 channel, periodic x, walls, "
                             "g = 1e-5, TRT lambda 0.8, Lambda 3/16 (error: |f_marched - f_exact|)", "rows": rows})
    fig, ax = figures._new("(e) Halfway bounce-back offset of the Poiseuille profile, TRT")
    Ls = np.linspace(0.0, 1.05, 50)
    ax.plot(Ls, (16 * Ls - 3) / 24, "-", color="0.3", label="(16 Lambda - 3) / 24")
    for ny in STEADY_NY[case.mode]:
        pts = [(L, o) for n, L, o, _ in offsets if n == ny]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", mfc="none", label=f"exact discrete steady state, ny = {ny}")
    figures.label_axes(ax, "Lambda [-]", "offset / (g h^2 / nu) [-]", ax.get_title())
    case.add_figure("bounce_back_offset.png", fig, "(e) The uniform offset of the exact discrete Poiseuille profile "
                    "from the parabola with walls at the half-way links, in units of g h^2 / nu, against the TRT Lambda.")
    case.add_figure("work_precision.png", figures.work_precision_figure(wp, ylabel="max |S(f) - f| or |f_marched - f_exact| [-]"),
                    "(e) Work-precision on the Zou-He channel: Newton with sparse LU against time marching "
                    "(wall time of lbde_operator's own timers).")


def body(case):
    tool = Tool(tool_path(case.lbde))
    thr, variants = [], []
    periodic_part(case, tool, thr, variants)
    dispersion_part(case, tool, thr, variants)
    sw = shear_part(case, tool, thr, variants)
    stability_part(case, tool, thr, variants)
    bud = budget.Budget()
    steady_part(case, tool, thr, variants, bud)
    # error budget of (a) and (b), from their tables and thresholds: (a) a comparison at round-off (its differencing
    # floor: eps / h of the central differences, h = 2e-4); (b) the symbol's O(k^2) discretization error
    for v in variants:
        if v["name"].startswith("(a) periodic operator"):
            for r in v["rows"]:
                bud.add(f"(a) {r['variant']}: max |A_solver(k) - A(k)|", r["N"], r["error"], 0.0,
                        "exact: the symbol (the figure is J's differencing error + round-off)", "n/a: direct",
                        double_floor=budget.DOUBLE_EPS / 2e-4)
    for t in thr:
        if t["name"].startswith("(b)") and "at k = 2 pi/" in t["name"]:
            bud.add(t["name"], None, float(t["value"]), float(t["value"]), "continuum nu, c_s (Lallemand & Luo 2000)",
                    "n/a: direct (the symbol's eigenvalues)")
    thr.append(bud.threshold())
    variants.append(bud.variant(roundoff="not measured (a tool without a perturbed-input run); double floor of (a): "
                                         "eps / h, h = 2e-4 the differencing step"))
    params = {"periodic lattice N": PERIODIC_N[case.mode], "u0 (periodic check)": "(0.05, 0.02)",
              "differencing step h": "2e-4 (Richardson: (4 D(h) - D(2h)) / 3)",
              "stability scan": "48 x 48 half zone + compass search; du = 0.02, bisection to du/2^14; |z| <= 1 + 1e-9",
              "stability lambdas": str(LAMBDAS[case.mode]), "shear wave": f"k = {sw['k']:.6g}, z = {sw['z'][0]:.15g}",
              "tool wall time per command [s]": ", ".join(f"{k} {v:.2f}" for k, v in tool.wall.items())}
    notes = [
        "The operator analysed is the solver's: every column of J is lb::Fluid::step() applied to a perturbed state "
        "(lbde_operator, operator/solver_step.cpp), so a change in the sweep, the boundaries or the forcing changes J. "
        "The symbol A(k) is written independently (operator/lattice_symbol.cpp, its own weight and velocity tables).",
        "Eigenvalue distances are larger than the block errors because some eigenvalues of A(k) are defective or "
        "nearly so (a Jordan block of size 2 moves by the square root of a perturbation): the entry-by-entry block "
        "comparison is the round-off test; the eigenvalue comparison is the spectral one. The mutant rows show that "
        "the streaming-reversed symbol has the same spectrum (k -> -k permutes the wavevectors) but not the same blocks.",
        "The shear wave along x with u0 along x is an exact nonlinear solution of the Navier-Stokes equations (the "
        "u_y^2 terms enter Pi_yy only), so the measured deviation from z^n is far below the a^2 bound; its deviation "
        "from the continuum exp(-nu k^2 t) is the O(k^2) viscosity error of (b).",
        "Fixed disk, simple bounce-back: the largest |z| of J is 1 + 3.0e-9, the same with differencing steps 1e-7 "
        "and 1e-5: the conditioning of eigenvalues on the unit circle (the conserved mass, the staggered mode) in a "
        "dense eigensolver, not growth: the marched mass grows by 1.1e-16 per step and the marched state is steady to "
        "1e-16. Bouzidi's z - 1 (table) is a real mass change per step of its interpolation in this closed domain.",
        "Stability boundary: for lambda >= 0.7 (BGK, and TRT at both Lambda) it is |u0| = 1 - c_s = 0.4226 "
        "(Ma_max = 0.732) along both directions: the downstream sound speed |u0| + c_s then reaches the lattice "
        "speed 1, a CFL-type limit of the streaming; below lambda = 0.7 the limit is lower and depends on direction "
        "and, for TRT, on Lambda (table). Not a threshold: no published figure is checked here.",
        "Not covered here: the adaptive-step HET's lambda range (issue 'Mach-bounded runs'), not on this branch.",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
