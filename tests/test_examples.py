"""The scenes of examples/ run (exit 0) and write their ParaView files: fields.pvd with .vti
snapshots (scenes with a fluid), particles.pvd with .vtp snapshots, every file a .pvd names
present; examples/README.md describes each scene."""
import pathlib
import re

import pytest

from conftest import ROOT, run

EXAMPLES = ROOT / "examples"
SCENES = {"channel_disk": True, "bonded_pile": False, "het_sample": True}  # name: has a fluid


def test_every_example_is_tested_and_described():
    assert {p.stem for p in EXAMPLES.glob("*.toml")} == set(SCENES)
    readme = (EXAMPLES / "README.md").read_text()
    for name in SCENES:
        assert f"## `{name}.toml`" in readme, f"examples/README.md has no section on {name}.toml"


def pvd_files(pvd):
    names = re.findall(r'file="([^"]+)"', pvd.read_text())
    assert names, f"{pvd} lists no snapshot"
    return [pvd.parent / n for n in names]


@pytest.mark.parametrize("name", sorted(SCENES))
def test_example_runs_and_writes_paraview_files(lbde, tmp_path, name):
    out = tmp_path / name
    r = run(lbde, "run", EXAMPLES / f"{name}.toml", "--out", out, "--threads", "1", "--quiet", timeout=300)
    assert r.returncode == 0, r.stderr
    kinds = [("particles.pvd", ".vtp")] + ([("fields.pvd", ".vti")] if SCENES[name] else [])
    for pvd, ext in kinds:
        files = pvd_files(out / pvd)
        assert len(files) >= 2, f"{name}: {pvd} has {len(files)} snapshot(s), the examples show an evolution"
        for f in files:
            assert f.suffix == ext and f.is_file() and f.stat().st_size > 0, f"{name}: {f} missing or empty"
