#!/usr/bin/python3
"""Stability on hard cases: BGK/TRT stability maps, hard-case refusals, divergence-scan cost.

Physics and scenes
    1. Stability maps over (lambda, Ma), Ma = u_max / c_s, c_s = 1/sqrt(3) (lattice units), for BGK,
       TRT (magic Lambda = 3/16) and the HET's TRT (Lambda = 0.36, kept while run.max_mach lowers
       lambda+ towards 1/2), each cell run for a fixed number of steps:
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

Error budget (harness/budget.py, in maps.py): the judged shear-wave corner error with its
    discretization error (against the analytic wave), iteration error "n/a: transient" and round-off
    floor (the worst corner cell repeated with Ma x (1 + 1e-14)), round-off <= 1 % of it; the map
    verdicts, hard cases and counts are outcomes and the divergence-scan cost is a timing: no budget.

Thresholds: named constants next to what they check, in each study's module: maps.py (1),
    hard_cases.py (2), divergence_cost.py (3). The case composes the three studies in this order.
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case  # noqa: E402
from harness import baseline as bl  # noqa: E402
from stability import divergence_cost, hard_cases, maps  # noqa: E402

TITLE = "Stability on hard cases: BGK/TRT stability maps, hard-case refusals, divergence-scan cost"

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
CASE = Case("stability", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)
STUDIES = (maps, hard_cases, divergence_cost)  # each runs its scenes and adds its part of the report


def body(case):
    for study in STUDIES:
        study.study(case)


if __name__ == "__main__":
    sys.exit(CASE.main(body))
