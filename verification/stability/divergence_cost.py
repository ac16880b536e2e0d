"""Study 3 of the stability case: the cost of the run-time divergence scan, wall time with
run.divergence_every = 1 against 10^9, best of REPS repetitions, single thread."""
from __future__ import annotations

import numpy as np

from harness import figures, report
from harness import thresholds as th

from .common import DISK, POIS, run_raw

REPS = {"gate": 3, "full": 5}
NEVER = 10**9

# --- thresholds, next to the reference they check ----------------------------------------------
DIV_COST_LIMIT = 2.0       # % of a step at the default cadence run.divergence_every = 200


# ---------------------------------------------------------------------------------------------
# 3. divergence-scan cost
def divergence_cost(case, mode):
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
                raw = run_raw(case.lbde, scene, case.work / "divcost" / f"{scene.stem}_{every}",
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


def study(case):
    """Time the scan; add its thresholds, table, figure and note."""
    mode = case.mode
    cost = divergence_cost(case, mode)
    for c in cost:
        case.thresholds.append(th.at_most(f"divergence scan at run.divergence_every = 200, % of a step: {c['scene']}",
                              c["pct_default"], DIV_COST_LIMIT))
    case.variants.append({"name": "divergence-scan cost (best of %d; N column unused)" % REPS[mode],
                     "rows": [report.make_row(0, float("nan"), None, None, scene=c["scene"],
                                              wall_every_step_s=c["wall_every1_s"], wall_never_s=c["wall_never_s"],
                                              step_s=c["step_s"], scan_s=c["scan_s"],
                                              pct_of_step_every_step=c["pct_every_step"],
                                              pct_of_step_default_200=c["pct_default"]) for c in cost]})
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
    case.add_figure("divergence_cost.png", fig,
                    "Cost of the run-time divergence scan as a percentage of "
                 "one step: (wall time with run.divergence_every = 1 minus wall time with 10^9) / steps, divided by "
                 "the step time; best of the repetitions, single thread.")
    case.notes += [
        "Divergence-scan cost method: each scene is run REPS times with run.divergence_every = 1 and 10^9, "
        "interleaved, single thread; the best (minimum) wall time of each is kept; the scan cost per scan is the "
        "difference over the number of steps, the step cost is the best step_time_s / steps (summary.json, which "
        "excludes the scan). The percentage at the default cadence is scan / (200 step).",
    ]
    case.parameters["divergence-cost repetitions"] = REPS[mode]
