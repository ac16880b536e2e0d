"""The HET's regression baseline: the deterministic quantities per seed are compared with the
committed values; a changed packing fails, an unchanged one passes."""
import json
import sys
from pathlib import Path
from types import SimpleNamespace

HET = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(HET))
import het_baseline  # noqa: E402


def campaign_folder(tmp_path, packing_fraction=0.82, bonds=1189):
    (tmp_path / "samples" / "s1").mkdir(parents=True)
    (tmp_path / "samples" / "s1" / "sample.json").write_text(json.dumps(
        {"packing": {"n": 806, "packing_fraction": packing_fraction, "coordination_number": 3.35},
         "n_drilled": 641, "n_removed_by_drilling": 165, "M0": 0.346, "r_max": 3.29e-4}))
    (tmp_path / "runs" / "t1").mkdir(parents=True)
    (tmp_path / "runs" / "t1" / "summary.json").write_text(json.dumps(
        {"dem": {"particles": 641, "bonds_created": bonds, "bonds_beyond_strength": 0, "substeps": 20, "dt": 2.5e-5}}))
    return SimpleNamespace(runs={"t1": {"seed": 1}}, groups={"main": ["t1"]})


def test_unchanged_campaign_passes_and_a_changed_packing_fails(tmp_path):
    camp = campaign_folder(tmp_path / "a")
    base = tmp_path / "baseline.json"
    reports = tmp_path / "reports"
    assert het_baseline.check(tmp_path / "a", camp, "reduced", reports, update=True, path=base) == 0
    assert het_baseline.check(tmp_path / "a", camp, "reduced", reports, path=base) == 0
    moved = campaign_folder(tmp_path / "b", packing_fraction=0.82 * (1 + 1e-8))
    assert het_baseline.check(tmp_path / "b", moved, "reduced", reports, path=base) == 1
    fewer_bonds = campaign_folder(tmp_path / "c", bonds=1188)
    assert het_baseline.check(tmp_path / "c", fewer_bonds, "reduced", reports, path=base) == 1
