"""The HET's regression baseline (verification/harness/baseline.py): the quantities of a campaign
that the code determines exactly, per seed, for each mode's configuration.

Deterministic, so compared at round-off level: each seed's packing and drilling (disks packed and
left after drilling, packing fraction, coordination number, initial mass M0, largest radius) and,
per run of the main ensemble, what the solver derives before the first step (disks, bonds created,
bonds beyond their strength, DE sub-steps per LB step, DE step). Not in the baseline: anything
after the flow starts (erosion times, k_d, Me/M0): the bonded sample under flow is chaotic, a change
of the code at round-off level moves them (the ensemble's intervals say by how much).
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent.parent / "verification"))
from harness import baseline as bl  # noqa: E402

BASELINE = HERE / "baseline.json"
# baseline section of each campaign configuration's mode (case.py --mode reduced runs "default")
SECTION = {"default": "reduced", "smoke": "smoke", "full": "full"}
COUNT = dict(sense="both", rel=0.0, abs=0.5)     # a count: any change
EXACT = dict(sense="both", rel=1e-9, abs=0.0)    # a float the code determines to round-off


def figures(work: Path, camp) -> list:
    """Figures of the campaign in `work` (campaign.Campaign camp): samples and main-group runs."""
    figs = []
    seeds = sorted({camp.runs[t]["seed"] for t in camp.groups["main"]})
    for s in seeds:
        f = work / "samples" / f"s{s}" / "sample.json"
        if not f.is_file():
            continue
        d = json.loads(f.read_text())
        p = d.get("packing", {})
        figs += [bl.figure(f"seed {s}: disks packed", p.get("n"), **COUNT),
                 bl.figure(f"seed {s}: disks after drilling", d.get("n_drilled"), **COUNT),
                 bl.figure(f"seed {s}: disks removed by drilling", d.get("n_removed_by_drilling"), **COUNT),
                 bl.figure(f"seed {s}: packing fraction", p.get("packing_fraction"), **EXACT),
                 bl.figure(f"seed {s}: coordination number", p.get("coordination_number"), **EXACT),
                 bl.figure(f"seed {s}: initial mass M0 [kg]", d.get("M0"), **EXACT),
                 bl.figure(f"seed {s}: largest radius [m]", d.get("r_max"), **EXACT)]
    for tag in sorted(camp.groups["main"]):
        f = work / "runs" / tag / "summary.json"
        if not f.is_file():
            continue
        dem = json.loads(f.read_text()).get("dem", {})
        figs += [bl.figure(f"{tag}: disks", dem.get("particles"), **COUNT),
                 bl.figure(f"{tag}: bonds created", dem.get("bonds_created"), **COUNT),
                 bl.figure(f"{tag}: bonds beyond strength at the start", dem.get("bonds_beyond_strength"), **COUNT),
                 bl.figure(f"{tag}: DE sub-steps per LB step", dem.get("substeps"), **COUNT),
                 bl.figure(f"{tag}: DE step [s]", dem.get("dt"), **EXACT)]
    return figs


def report_blocks(cmp: dict) -> list:
    """Blocks of the HET report (rendered by harness.report): baseline and now of every figure."""
    head = f"Regression baseline: the deterministic quantities per seed ({cmp.get('status')}, mode {cmp.get('mode')})"
    if cmp.get("status") != "compared":
        return [("h2", head), ("p", f"No committed baseline for this mode ({cmp.get('path')}).")]
    def g(v, fmt=".10g"):
        return "–" if v is None else format(v, fmt)
    rows = [[e["name"], g(e.get("baseline")), g(e.get("now")), g(e.get("tolerance"), ".3g"), e["status"]]
            for e in cmp.get("entries", [])]
    counts = ", ".join(f"{n} {k}" for k, n in cmp.get("counts", {}).items())
    return [("h2", head),
            ("p", "Compared at round-off level with validation/het/baseline.json (het_baseline.py); a "
                  f"regression fails the case. {counts}."),
            ("table", ["figure", "baseline", "now", "tolerance", "status"], rows)]


def compare(work: Path, camp, mode: str, path: Path = BASELINE) -> dict:
    return bl.compare(figures(work, camp), path, mode)


def check(work: Path, camp, mode: str, reports: Path, update: bool = False, path: Path = BASELINE) -> int:
    """Compares (or, with update, first writes) the mode's baseline; stores the comparison in the
    HET report's result.json (the index lists its regressions); returns 1 on a regression."""
    figs = figures(work, camp)
    cmp, lines = bl.gate(figs, path, mode, "het", write=update)
    for line in lines:
        print(f"[het] {line}", flush=True)
    res = reports / "validation" / "het" / "result.json"
    if res.is_file():
        r = json.loads(res.read_text())
        r["baseline"] = cmp
        res.write_text(json.dumps(r, indent=1))
    return 1 if cmp.get("regressions") else 0
