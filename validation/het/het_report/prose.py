"""Text of the HET report: the reference, the experimental context, what did not come out, the method."""
from __future__ import annotations

import math

from analysis import erosion, verdicts
from analysis.bonds import NEAR_HOLE, bond_mechanism

from .common import ONSET_FRACTION, force_ratio, get, label, last, num, run_damping, study_groups


REFERENCE = {
    "description": "Coupled LB-DE simulations of the 2D Hole Erosion Test at a fixed pressure drop "
                   "for several inter-particle cohesions C/d = Cs/d = -Cn/d, against the findings of "
                   "the paper's section 3: the eroded fraction Me/M0 against time (Fig. 5), the "
                   "erosion rate per unit pipe area against time (Fig. 6) and against the wall shear "
                   "stress tau = R dP / L (eq. 10), with the least-squares fit of the linear erosion "
                   "law rate = k_d (tau - tau_c) (eq. 9, Fig. 7), and snapshots of the flow (Fig. 4).",
    "source": "A coupled discrete element - lattice Boltzmann method to investigate internal erosion "
              "in soil, F. Lominé, L. Sibille, D. Marot, Proc. 2nd International Symposium on "
              "Computational Geomechanics (ComGeo II), Cavtat-Dubrovnik, 2011, sections 2.4 and 3, eqs. 9-10, "
              "Figs. 4-7; erosion law and HET: Wan & Fell, J. Geotech. "
              "Geoenviron. Eng. 130(4), 373-380 (2004); analytic HET solution: Bonelli & Brivois, "
              "Int. J. Numer. Anal. Meth. Geomech. 32, 1573-1595 (2008)",
}


# Wan & Fell (2004) write the erosion rate per unit area of the hole as C_e (tau - tau_c)
# [kg s^-1 m^-2] with tau in N/m^2, so C_e is in s/m, and grade soils by the erosion rate index
# I = -log10(C_e) in six groups, from I < 2 (extremely rapid) to I > 6 (extremely slow).
# k_d of eq. 9 (rate in kg m^-2 s^-1, tau in Pa) has the same unit: kg m^-2 s^-1 Pa^-1 = s/m.
WAN_FELL_CE = (1e-6, 1e-1)      # s/m: I from 6 to 1, the span of Wan & Fell's (2004) index groups


WOLF_CREEK_I = (3.5, 5.2)       # HET on 20 Wolf Creek Dam samples, Wahl & Erdogan (2008), USBR PAP-977


WAN_FELL_TEXT = (
    "Wan & Fell (2004) write the rate of erosion per unit area of the hole as C_e (tau - tau_c), in "
    "kg s^-1 m^-2 with tau in N/m^2 = Pa, so their coefficient of soil erosion C_e is in "
    "kg m^-2 s^-1 Pa^-1 = s/m, the unit of k_d here: the values compare without a conversion factor. "
    "They grade soils by the erosion rate index I = -log10(C_e), C_e in s/m, in six groups from I < 2 "
    "(extremely rapid) to I > 6 (extremely slow), so the experimental scale of their hole erosion "
    "tests runs over C_e of about 1e-6 to 1e-1 s/m (I = 6 to 1; this span is the range of their "
    "index groups, not a number re-read from their per-soil table, which this report could not "
    "consult). As one measured example in the same units, hole erosion tests on 20 samples of Wolf "
    "Creek Dam gave I from 3.5 to 5.2 (Wahl & Erdogan 2008, US Bureau of Reclamation report "
    "PAP-977), i.e. C_e from 6.3e-6 to 3.2e-4 s/m. k_d does not depend on the disk depth t (Me and "
    "A = 2 L t both scale with t) but it does on the grains' density and the 2D packing: the disks "
    "of this model are not a soil, so the comparison places the fitted values on the experimental "
    "scale as an order of magnitude; it is not a check.")


def onset_text(extra: list) -> list:
    """The dP sweeps (same cohesion and damping): between which pressure drops erosion starts."""
    out = []
    for (c, dmp), es in study_groups(extra, "dP [Pa]", ("C/d [N/m]", "local damping")).items():
        lab = f"C/d = {c:g} N/m, local damping {dmp:g}"
        no = [e for e in es if not (e["final Me/M0"] >= ONSET_FRACTION)]
        yes = [e for e in es if e["final Me/M0"] >= ONSET_FRACTION]
        if yes and no:
            lo = max((e for e in no if e["dP [Pa]"] < yes[0]["dP [Pa]"]), key=lambda e: e["dP [Pa]"],
                     default=None)
            hi = yes[0]
            out.append(f"{lab}: erosion (final Me/M0 >= {ONSET_FRACTION:g}) starts between "
                       f"dP = {num(lo['dP [Pa]']) if lo else '–'} Pa (tau0 t/(C/d) = "
                       f"{num(lo['tau0 t/(C/d)'], '.3g') if lo else '–'}) and dP = {num(hi['dP [Pa]'])} Pa "
                       f"(tau0 t/(C/d) = {num(hi['tau0 t/(C/d)'], '.3g')}) for the simulated durations."
                       + (f" The run at dP = {num(hi['dP [Pa]'])} Pa was stopped by the solver as diverged after "
                          f"{hi['simulated time [s]']:.3g} s (Me/M0 = {hi['final Me/M0']:.3g} by then): the "
                          "flow through the widened hole at this dP is beyond what this lattice resolves "
                          "(the solver's divergence check, summary.json failure)."
                          if hi["status"] == "diverged" else ""))
        elif yes:
            out.append(f"{lab}: every run of the sweep erodes (lowest dP = {num(yes[0]['dP [Pa]'])} Pa).")
        else:
            out.append(f"{lab}: no run of the sweep erodes (highest dP = {num(es[-1]['dP [Pa]'])} Pa, "
                       f"tau0 t/(C/d) = {num(es[-1]['tau0 t/(C/d)'], '.3g')}).")
    return out


def damping_text(extra: list) -> list:
    """The damping study (same cohesion and dP, several local damping values), run by run."""
    out = []
    for (c, dp), es in study_groups(extra, "local damping", ("C/d [N/m]", "dP [Pa]")).items():
        parts = []
        for e in es:
            t25, t50 = e["t(Me/M0=0.25) [s]"], e["t(Me/M0=0.5) [s]"]
            parts.append(f"damping {e['local damping']:g}: final Me/M0 = {e['final Me/M0']:.3g} after "
                         f"{e['simulated time [s]']:.3g} s, t(0.25) = {num(t25, '.3g') if isinstance(t25, float) else t25}, "
                         f"t(0.5) = {num(t50, '.3g') if isinstance(t50, float) else t50}, "
                         f"bonds broken {e['bonds broken']} of {e['bonds created']}")
        out.append(f"C/d = {c:g} N/m, dP = {dp:g} Pa: " + "; ".join(parts) + ".")
    return out


def diagnosis(runs, found) -> list:
    """Plain statements for what did not come out (runs: pipeline analyses; found: verdicts.judge)."""
    out = []
    none = [a for a in runs if not (a.final_fraction > 0)]
    if none:
        for a in none:
            broken = last(a.run.timeseries, "bonds_broken")
            tau0 = float(erosion.shear_stress(a.d_h, a.dP, a.L))  # eq. 10
            out.append(
                f"Nothing was eroded in the run {a.run.name} ({label(a)}, dP = {a.dP:g} Pa): Me(t) = 0 "
                f"over the whole {a.t[-1] if a.t.size else 0:.3g} s simulated"
                + (f", with {broken} bond(s) broken" if broken is not None else "")
                + f". The initial wall shear stress is tau0 = (d_h/2) dP/L = {tau0:.3g} Pa, so the mean "
                f"shear force on one wall grain, of order tau0 d t = {tau0 * a.d_mean * a.thickness:.3g} N, "
                f"is {force_ratio(a.run.meta):.3g} times the bond strength C = (C/d) d = "
                f"{a.cohesion * a.d_mean:.3g} N"
                + (": the mean fluid load is below what breaks a bond, consistent with no grain "
                   "detaching at this pressure drop" if force_ratio(a.run.meta) < 1.0 else
                   ": the mean fluid load exceeds a bond's strength, yet no grain left the sample")
                + ". The findings that need erosion cannot be checked on this run.")
    for a in runs:
        if 0 < a.final_fraction < verdicts.SUCCESS_FRACTION:
            n_rm, broken = last(a.run.timeseries, "removed_count"), last(a.run.timeseries, "bonds_broken")
            created = get(a.run.summary, "dem", "bonds_created")
            out.append(
                f"Only a small part of the sample eroded in the run {a.run.name} ({label(a)}): final "
                f"Me/M0 = {a.final_fraction:.3g}" + (f" ({n_rm} grains)" if n_rm is not None else "")
                + f" after {a.t[-1]:.3g} s" + (f"; bonds broken: {broken}" if broken is not None else "")
                + (f" of {created} created" if created is not None else "")
                + f". The initial grain shear force over bond strength is tau0 t/(C/d) = "
                f"{force_ratio(a.run.meta):.3g}.")
    for a in runs:
        end = a.end_rate_ratio
        if 0 < a.final_fraction < verdicts.SUCCESS_FRACTION and math.isfinite(end) and end > 0:
            out.append(
                f"The run {a.run.name} ({label(a)}) was still eroding when it ended at {a.t[-1]:.3g} s: "
                f"the rate at the end is {end:.2f} of its peak and Me/M0 = {a.final_fraction:.3g}, so the "
                "simulated time is too short to see whether erosion is limited"
                + (" or to reach Me/M0 = 0.5" if a.times_to[0.5] is None else "") + ".")
    for a in runs:
        m = bond_mechanism(a)
        if m and m["breaks"] and m["t25"] is not None:
            near, band = m["near_hole_share"], m["near_hole_band_share"]
            at_hole = near is not None and near > 1.5 * band
            out.append(
                f"Mechanism, {label(a)}: of {m['breaks']} bond failures, {m['wall_breaks']} are grain-to-wall "
                "bonds" + (f" (the first at {m['first_wall_s']:.3g} s)" if m["first_wall_s"] is not None else "")
                + f"; before Me/M0 = 0.25 ({m['t25']:.3g} s) {m['breaks_before_t25']} bonds had failed, "
                f"{m['wall_before_t25']} of them to the walls, and a share {near:.2f} of them lay within "
                f"{NEAR_HOLE:g} mean diameters of the initial hole walls, a band holding a share {band:.2f} of the "
                "sample's height (figure bond_failures.png); 90 % of all failures happened by "
                f"{m['t90_s']:.3g} s. "
                + ("The failures concentrate at the hole walls, as erosion by the wall shear (eq. 9) supposes."
                   if at_hole else
                   "The bonds do not fail preferentially at the hole walls: the sample loosens in its bulk and is "
                   "carried out, rather than worn from the hole walls by the wall shear stress that eq. 9 relates "
                   "the rate to; nothing then ties the rate to tau.")
                + (f" A bond breaks in tension at an elongation |Cn|/kn = (C/d)/(kn/d) = {m['break_elongation_m']:.2g} m, "
                   f"{m['break_elongation_m'] / a.d_mean:.1e} of a grain diameter: nanometres of relative displacement "
                   "between neighbours break a bond"
                   + (", and the elastic response of the undamped bonded skeleton to the seepage load (about dP x H "
                      "per metre of depth, applied at once) is of that order" if run_damping(a.run) == 0 else "")
                   + " (the damping study below compares the sample with and without damping)."
                   if m["break_elongation_m"] else ""))
    for v in found:
        if v.verdict == verdicts.NOT_REPRODUCED:
            out.append(f"Finding ({v.key}) is NOT reproduced (n = {v.n}, {v.test}): {v.statistic}.")
    return out


def method_notes(runs) -> list:
    a = runs[0]
    return [
        "Eroded mass Me(t): the column removed_mass of timeseries.csv (cumulative mass of the disks "
        "taken out by the outlet sink, mass convention m = rho_s pi r^2 t); M0 from het_meta.json.",
        f"Erosion rate per unit pipe area of the figures of the rate in time: rate = (1/A) dMe/dt with A = 2 L t (both walls of the 2D "
        f"slot over the sample length; A = {a.area:.4g} m^2, constant as the slot widens). dMe/dt is the "
        "slope of the least-squares line (ordinary least squares, numpy) through the samples of Me in a centred "
        "window of width W, evaluated only where the whole window lies in the record; W is 1/20 of the "
        "active erosion period (onset to 95 % of the final Me), at least 5 sample intervals, so that a "
        "window holds about 5 % of the eroded grains and the staircase of discrete grains is averaged.",
        "Mean hole diameter D(t): for each particles_series.csv snapshot, the solid fraction phi_w(y) of "
        "a horizontal band of height w = d_mean across the sample [x_in, x_out], computed exactly (area of "
        "each disk inside the band rectangle, closed form; no grid sampling). D is the height of the "
        "connected band around the axis y = H/2 where phi_w < 0.5 phi_intact, phi_intact being the solid "
        "fraction of the intact sample (first snapshot, the two bands between walls and hole shrunk by "
        "one d_mean); crossings are interpolated linearly. A band one diameter high crosses half the "
        "packing fraction at the grains' surface, so D is the gap between the hole's walls. For "
        "comparison the figure also shows D_mass = d_h + Me / (rho_d L t), the diameter if both walls "
        "receded evenly.",
        "The figures of Me/M0 and of the hole diameter use these measures. What the verdicts judge (the rate "
        "from the sample's own loss M_s on non-overlapping windows, tau = R dP_s / L with the measured drop dP_s, "
        "the fixed fit window and the block-bootstrap intervals) is analysis/measure.py, the same code the "
        "campaign runs (analyse_run.py), stated in full above under 'The measurements they judge'.",
    ]
