#!/usr/bin/python3
"""Oblique impact of a disk on a wall with Coulomb friction: rebound velocity, spin, angle.

Physics
    A free disk (radius r, no initial spin) hits the fixed wall y = 0 with speed V at the
    incident angle theta from the wall normal: v_n = V cos theta towards the wall, v_t = V sin theta
    along it (in the spirit of Chung & Ooi 2011, test 4: constant resultant velocity, incident
    angle varied). Normal force: linear spring kn delta (+ the dashpot of dem.restitution = e);
    tangential force: the paper's elastic-plastic law dFs = -ks dus with |Fs| <= Fn tan(Phi)
    (section 2.1, no cohesion), acting at the contact point and giving the disk a torque r Fs.
    Scene: oblique_wall.toml (paper parameters kn/d = 150e6 N/m^2, ks/kn = 0.4, Phi = 20 deg,
    r = 2.53e-4 m, 2650 kg/m^3, unit thickness; V = 0.05 m/s).

Reference: rigid-body impulse theory (e.g. Maw, Barber & Fawcett, Wear 38, 101 (1976); Wu,
Thornton & Li, Proc. R. Soc. A 465, 937 (2009); Chung & Ooi, Granular Matter 13, 643 (2011))
    mu = tan(Phi), k = I / (m r^2) (disk convention k = 1/2; sphere k = 2/5),
    normal:  v_n' = e v_n;   normal impulse J_n = m (1 + e) v_n.
    Gross sliding through the whole contact, i.e. tan theta > mu (1 + e)(1 + 1/k):
        J_t = mu J_n:  v_t' = v_t - mu (1 + e) v_n,
                       omega' = -mu (1 + e) v_n / (k r)       (spin, counter-clockwise positive),
                       rebound angle theta' = atan(v_t' / v_n').
    Below the transition the contact point sticks; the rigid-body (rolling) limit
    v_t' = v_t / (1 + k), omega' = -v_t' / r is shown for orientation only: with a tangential
    spring the compliant contact differs from it (tangential elastic rebound, Maw et al. 1976),
    so no threshold is put there.
    In the linear-spring model the gross-sliding result is exact, not only rigid-body: with
    |Fs| = mu kn delta throughout, J_t = mu integral(kn delta dt) = mu J_n, because the dashpot
    term integrates to c [delta] = 0 over the contact.

Measured
    Final velocity and spin of the disk from particles_series.csv after the contact has ended
    (contact onset and end from the overlap r - y, interpolated inside the step), for theta =
    0 ... 89 deg at dt = t_c / (N - f), N in N_STEP (t_c = pi sqrt(m/kn), the damped half period
    for e < 1) and f in END_SHIFTS, which moves the contact end within the step; errors are the
    worst over f (values shown: f = 0).
    Variants: paper friction Phi = 20 deg with e = 1 and e = 0.5; mu = 0.092 (the alumina friction
    coefficient of Chung & Ooi's test 4) with e = 1; full mode adds the sphere mass convention
    and dt = t_c / 1000.

Thresholds (named constants below)
    over every incident angle in gross sliding (tan theta >= tan theta_c, theta_c the rigid-body
    transition): |v_t'/v_t'_ref - 1|, |omega'/omega'_ref - 1|, |theta'/theta'_ref - 1|
    <= LIMIT_SLIDING = 1e-2 (acceptance criterion), and |v_n'/(e v_n) - 1| <= LIMIT_SLIDING.
    Error budget (harness/budget.py): each judged worst relative error with its discretization
    (time-step) error against the rigid-body result (exact for the model in gross sliding), its
    iteration error "n/a: transient" and its round-off floor: the run of the worst angle at f = 0
    repeated with the incident velocity x (1 + 1e-14) (the same dimensionless impact),
    |error - error of that run|; round-off <= 1 % of the discretization error.
"""
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, budget, dem, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "DEM: oblique impact with friction on a wall (rebound velocity, spin, angle)"
SCENE = HERE / "oblique_wall.toml"
ANGLES_DEG = [0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70, 75, 80, 85, 89]
N_STEP = {"gate": (100,), "full": (100, 1000)}       # N = t_c / dt
PHASE = 0.37                                          # contact onset at (5 + phase) dt
END_SHIFTS = {"gate": (0.0, 0.5), "full": (0.0, 0.25, 0.5, 0.75)}  # dt = t_c/(N - f): contact end moves by f
MU_CHUNG_OOI = 0.092                                  # Chung & Ooi (2011), test 4, alumina friction coefficient
VARIANTS = {  # key: (label, friction angle [deg], restitution e)
    "phi20_e1": ("Phi = 20 deg (paper), e = 1", 20.0, 1.0),
    "phi20_e05": ("Phi = 20 deg (paper), e = 0.5", 20.0, 0.5),
    "mu0092_e1": ("mu = 0.092 (Chung & Ooi test 4), e = 1", math.degrees(math.atan(MU_CHUNG_OOI)), 1.0),
}
CONVENTIONS = {"gate": ("disk",), "full": ("disk", "sphere")}

# --- thresholds, next to the reference they check ----------------------------------------
LIMIT_SLIDING = 1e-2   # gross sliding: rigid-body impulse result within 1 % (acceptance criterion)

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
# Rows of one N are told apart by theta_deg (row_id); the default tolerances otherwise.
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("theta_deg", "figure"))

REFERENCE = {
    "description": "Oblique impact of a free disk on a wall at constant speed V and incident angle theta: "
                   "rebound tangential velocity v_t', spin omega' and rebound angle theta' = atan(v_t'/v_n') "
                   "against the rigid-body impulse theory; in gross sliding (tan theta > mu (1+e)(1+1/k), "
                   "k = I/(m r^2)) v_t' = v_t - mu (1+e) v_n and omega' = -mu (1+e) v_n/(k r).",
    "source": "Maw, Barber & Fawcett, Wear 38, 101-114 (1976); Wu, Thornton & Li, Proc. R. Soc. A 465, "
              "937-960 (2009); Chung & Ooi, Granular Matter 13, 643-656 (2011), test 4; contact law: "
              "Lominé, Sibille & Marot, ComGeo II 2011 (A coupled discrete element - lattice Boltzmann method "
              "to investigate internal erosion in soil), section 2.1",
}
CASE = Case("dem_oblique_impact", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)

R = 2.53e-4      # m
RHO = 2650.0     # kg/m^3
V = 0.05         # m/s, incident speed


def rigid_body(theta_deg, mu, e, k):
    """Rigid-body rebound (v_t', v_n', omega', sliding?) for incident angle theta."""
    th_ = math.radians(theta_deg)
    vn, vt = V * math.cos(th_), V * math.sin(th_)
    sliding = vt > mu * (1.0 + e) * (1.0 + 1.0 / k) * vn        # contact point still sliding at the end
    if sliding:
        vt1 = vt - mu * (1.0 + e) * vn                            # J_t = mu J_n, J_n = m (1 + e) v_n
        w1 = -mu * (1.0 + e) * vn / (k * R)                       # I w' = -r J_t, I = k m r^2
    else:
        vt1 = vt / (1.0 + k)                                      # rolling limit: v_t' + r w' = 0
        w1 = -vt1 / R
    return vt1, e * vn, w1, sliding                               # v_n' = e v_n


def body(case):
    scene = runner.read_scene(SCENE)
    kn_over_d = scene["dem"]["kn_over_d"]
    kn = kn_over_d * 2.0 * R                          # wall contact: kn = (kn/d) 2r
    variants, thr, runs_all, data = [], [], [], {}
    bud, eps = budget.Budget(), budget.ROUNDOFF_PERTURBATION
    for convention in CONVENTIONS[case.mode]:
        m, inertia = dem.mass_properties(convention, R, RHO)
        k = inertia / (m * R * R)                    # k = I / (m r^2)
        t_c = math.pi * math.sqrt(m / kn)            # undamped wall contact: t_c = pi sqrt(m/kn)
        for key, (label, phi, e) in VARIANTS.items():
            mu = math.tan(math.radians(phi))
            zeta = dem.damping_ratio(e)
            t_cd = t_c / math.sqrt(1.0 - zeta * zeta)  # damped half period pi / (w0 sqrt(1 - zeta^2))
            theta_c = math.degrees(math.atan(mu * (1.0 + e) * (1.0 + 1.0 / k)))  # rigid-body transition
            for n in N_STEP[case.mode]:
                rows, meas = [], []
                worst = {"vt": 0.0, "w": 0.0, "angle": 0.0, "vn": 0.0}
                worst_at = {}  # q -> the angle of its worst error

                def errors(a, f, scale=1.0, tag=""):
                    """Relative errors of one run; scale: incident velocity x scale (a round-off run)."""
                    th_ = math.radians(a)
                    vn, vt = V * scale * math.cos(th_), V * scale * math.sin(th_)
                    rvt, rvn, rw, _ = (x * scale for x in rigid_body(a, mu, e, k))
                    rangle = math.degrees(math.atan2(rvt, rvn))
                    im = dem.normal_impact(case.lbde, SCENE, case.work / f"{key}_{convention}_N{n}" /
                                           f"theta{a}_shift{f}{tag}", True, R, vn, t_cd / (n - f), PHASE, n,
                                           sets={"dem.mass_convention": convention, "dem.friction_deg": phi,
                                                 "dem.restitution": e, "particles.0.velocity": [vt, -vn]})
                    vt1, vn1, w1 = float(im.last["vx"][0]), float(im.last["vy"][0]), float(im.last["omega"][0])
                    angle = math.degrees(math.atan2(vt1, vn1))
                    return {"vt": abs(vt1 / rvt - 1.0), "w": abs(w1 / rw - 1.0), "angle": abs(angle / rangle - 1.0),
                            "vn": abs(vn1 / rvn - 1.0)}

                for a in ANGLES_DEG:
                    th_ = math.radians(a)
                    vn, vt = V * math.cos(th_), V * math.sin(th_)
                    rvt, rvn, rw, sliding = rigid_body(a, mu, e, k)
                    rangle = math.degrees(math.atan2(rvt, rvn))
                    err = {"vt": 0.0, "w": 0.0, "angle": 0.0, "vn": 0.0}
                    for f in END_SHIFTS[case.mode]:   # worst over where the contact ends in the step
                        out = case.work / f"{key}_{convention}_N{n}" / f"theta{a}_shift{f}"
                        im = dem.normal_impact(case.lbde, SCENE, out, True, R, vn, t_cd / (n - f), PHASE, n,
                                                  sets={"dem.mass_convention": convention, "dem.friction_deg": phi,
                                                        "dem.restitution": e, "particles.0.velocity": [vt, -vn]})
                        runs_all.append(im.run)
                        vt1, vn1 = float(im.last["vx"][0]), float(im.last["vy"][0])
                        w1 = float(im.last["omega"][0])
                        angle = math.degrees(math.atan2(vt1, vn1))
                        e_now = {"vt": abs(vt1 / rvt - 1.0) if rvt != 0 else abs(vt1) / V,
                                 "w": abs(w1 / rw - 1.0) if rw != 0 else abs(w1) * R / V,
                                 "angle": abs(angle / rangle - 1.0) if rangle != 0 else abs(angle),
                                 "vn": abs(vn1 / rvn - 1.0)}
                        err = {q: max(err[q], e_now[q]) for q in err}
                        if f == 0.0:
                            shown = (vt1, vn1, w1, angle)
                    vt1, vn1, w1, angle = shown                # the figure and table show f = 0
                    in_sliding = math.tan(th_) >= math.tan(math.radians(theta_c))
                    if in_sliding:
                        for q in worst:
                            if err[q] >= worst[q]:
                                worst_at[q] = a
                            worst[q] = max(worst[q], err[q])
                    meas.append({"theta": a, "vt": vt1, "vn": vn1, "w": w1, "angle": angle, "sliding": in_sliding,
                                 "cp": vt1 + R * w1})
                    rows.append(report.make_row(n, max(err["vt"], err["w"], err["angle"]), None, im.run,
                                                theta_deg=a, regime="gross sliding" if in_sliding else "sticking",
                                                vt_rebound_over_V=vt1 / V, vt_rigid_over_V=rvt / V,
                                                spin_r_over_V=w1 * R / V, spin_rigid_r_over_V=rw * R / V,
                                                rebound_angle_deg=angle, rebound_angle_rigid_deg=rangle,
                                                err_vt=err["vt"], err_spin=err["w"], err_angle=err["angle"],
                                                err_vn=err["vn"], contact_point_vt_over_V=(vt1 + R * w1) / V))
                name = f"{label}, {convention} convention, dt = t_c/{n}"
                variants.append({"name": name + f" (error = worst of v_t', omega', theta'; rigid-body "
                                 f"transition theta_c = {theta_c:.2f} deg)", "rows": rows})
                n_slide = sum(1 for q in meas if q["sliding"])
                for q, qname in (("vt", "rebound tangential velocity v_t'"), ("w", "spin omega'"),
                                 ("angle", "rebound angle theta'"), ("vn", "normal rebound v_n' = e v_n")):
                    thr.append(th.at_most(f"{name}: gross sliding ({n_slide} angles >= {theta_c:.1f} deg), worst "
                                          f"relative error of {qname}", worst[q] if n_slide else None,
                                          LIMIT_SLIDING))
                    if n_slide:
                        a = worst_at[q]  # round-off: that angle's run at f = 0 with the velocity x (1 + eps)
                        ro = abs(errors(a, 0.0, 1.0 + eps, "_roundoff")[q] - errors(a, 0.0)[q])
                        bud.add(f"{name}: gross sliding, worst relative error of {qname} (at theta = {a} deg)", n,
                                worst[q], worst[q], "rigid-body impulse (exact in gross sliding)", None, ro)
                data[(key, convention, n)] = (meas, mu, e, k, theta_c)
    thr.append(bud.roundoff_threshold())
    variants.append(bud.variant(roundoff=f"|error - error of the worst angle's run at f = 0 with the incident velocity x "
                                         f"(1 + {eps:g})| (same dimensionless impact)"))
    th_fine = np.linspace(0.0, 89.0, 400)
    for key, (label, phi, e) in VARIANTS.items():
        meas, mu, e, k, theta_c = data[(key, "disk", N_STEP[case.mode][0])]
        ref = [rigid_body(a, mu, e, k) for a in th_fine]
        fig, axes = figures.plt.subplots(1, 3, figsize=(14.0, 4.2))
        x = [q["theta"] for q in meas]
        panels = ((axes[0], [q["vt"] / V for q in meas], [r_[0] / V for r_ in ref], "v_t' / V [-]",
                   "rebound tangential velocity"),
                  (axes[1], [q["w"] * R / V for q in meas], [r_[2] * R / V for r_ in ref], "omega' r / V [-]",
                   "rebound spin"),
                  (axes[2], [q["angle"] for q in meas], [math.degrees(math.atan2(r_[0], r_[1])) for r_ in ref],
                   "rebound angle theta' [deg]", "rebound angle atan(v_t'/v_n')"))
        for ax, y, yref, ylabel, title in panels:
            slide = np.array([rr[3] for rr in ref])
            ax.plot(th_fine[slide], np.array(yref)[slide], "k-", lw=1.2, label="rigid body, gross sliding")
            ax.plot(th_fine[~slide], np.array(yref)[~slide], "k--", lw=1.0, label="rigid body, rolling limit")
            ax.plot(x, y, "o", ms=5, mfc="none", color="C0", label="lbde (disk convention)")
            ax.axvline(theta_c, color="C3", lw=0.8, ls=":", label=f"sticking/sliding transition {theta_c:.1f} deg")
            ax.set_xlabel("incident angle theta [deg]")
            ax.set_ylabel(ylabel)
            ax.set_title(title, fontsize=10)
            ax.grid(True, alpha=0.3)
        axes[0].legend(fontsize=7)
        fig.suptitle(f"{label}, dt = t_c/{N_STEP[case.mode][0]}", fontsize=10)
        case.add_figure(f"oblique_{key}.png", fig,
                        f"{label}: rebound tangential velocity, spin and "
                     "rebound angle of the disk against the incident angle (markers), with the rigid-body impulse "
                     "theory (solid: gross sliding, thresholds apply; dashed: rolling limit of a rigid contact, "
                     "for orientation only) and the sticking/sliding transition tan theta_c = mu (1+e)(1+1/k) "
                     "(dotted). Below the transition the compliant tangential spring stores and returns energy, "
                     "so lbde departs from the rigid rolling limit, as Maw et al. (1976) describe.")

    params = {"kn/d": f"{kn_over_d:g} N/m^2", "ks/kn": scene["dem"]["ks_over_kn"], "radius": f"{R:g} m",
              "density": f"{RHO:g} kg/m^3", "incident speed V": f"{V:g} m/s", "incident angles": str(ANGLES_DEG),
              "N = t_c/dt (nominal)": str(N_STEP[case.mode]),
              "end shifts f (dt = t_c/(N - f))": str(END_SHIFTS[case.mode]),
              "mass conventions": str(CONVENTIONS[case.mode]),
              "variants": "; ".join(f"{v[0]}" for v in VARIANTS.values())}
    notes = [
        dem.convention_note(CONVENTIONS[case.mode],
                               "normal viscous dashpot of dem.restitution = e (e = 1: none) in the normal direction "
                               "only; no local damping", runs_all, "one-disk runs: per-step overhead dominates"),
        "Gross sliding is decided from the rigid-body criterion alone (tan theta >= mu (1+e)(1+1/k)), before any "
        "run; every angle on that side is tested. For ks/kn = 0.4 the contact slides from its first step there "
        "(ks v_t > mu kn v_n), so the tangential force is mu Fn through the whole contact and the rigid-body "
        "result is the exact solution of the model; the remaining error is the time discretisation.",
        "Spin sign: counter-clockwise positive. A disk sliding in +x on a wall below it is given negative spin "
        "by the friction at its bottom point.",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
