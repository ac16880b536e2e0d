"""The command line: info prints the derived lattice parameters without running; run writes every
promised output; --set reaches nested keys."""
import csv
import json
import pathlib
import tomllib

from conftest import run
from test_bad_input import GOOD


def test_info_prints_lattice_table(lbde, tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text(GOOD)
    r = run(lbde, "info", scene)
    assert r.returncode == 0, r.stderr
    for word in ("dt", "C = h/dt", "Mach", "Reynolds", "16 x 8"):
        assert word in r.stdout
    assert not (tmp_path / "summary.json").exists()


def test_run_writes_outputs(lbde, tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text(GOOD.replace("vtk = false", "vtk = true\nvtk_every = 2"))
    out = tmp_path / "out"
    r = run(lbde, "run", scene, "--out", out, "--set", "run.steps=4", "--set", "boundary.top.type=moving_wall",
            "--set", "boundary.top.velocity=[1e-4, 0]")
    assert r.returncode == 0, r.stderr
    assert "MLUPS" in r.stdout
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "ok" and s["steps"] == 4
    assert s["scene"]["boundary"]["top"]["velocity"] == [1e-4, 0.0]
    assert s["lattice"]["nx"] == 16 and s["lattice"]["ny"] == 8
    with open(out / "fields_final.csv") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0].keys()) == ["x", "y", "ux", "uy", "rho", "p", "solid"]
    assert len(rows) == 16 * 8
    pvd = (out / "fields.pvd").read_text()
    assert pvd.count("<DataSet") == 3  # steps 0, 2, 4
    assert (out / "fields_000000004.vti").exists()
    assert (out / "timeseries.csv").read_text().startswith("step,time,mass")


def test_keys_page_lists_every_key(lbde):
    r = run(lbde, "keys")
    assert r.returncode == 0
    for key in ("domain.lx", "collision.lambda", "boundary.<side>.type", "run.steady_tol", "output.vtk_every"):
        assert f"`{key}`" in r.stdout


def test_unset_switches_the_run_mode_and_mean_fields(lbde, tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text(GOOD.replace("steps = 5", "steady_tol = 1e-9"))
    out = tmp_path / "out"
    r = run(lbde, "run", scene, "--out", out, "--unset", "run.steady_tol", "--set", "run.steps=3",
            "--set", "output.mean_last=2", "--quiet")
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["steps"] == 3 and s["mean_last"] == {"from_step": 4, "to_step": 5}
    assert (out / "fields_mean.csv").exists()
    r = run(lbde, "run", scene, "--out", out, "--unset", "run.nothing")
    assert r.returncode == 2 and "key 'run.nothing': --unset: the scene has no such key" in r.stderr


def test_diverged_run_states_where_and_its_wall_time(lbde, tmp_path):
    """A run stopped as diverged (exit 3): summary.json says where, and how long it ran (a campaign's
    measured time counts its diverged runs too)."""
    box = pathlib.Path(__file__).resolve().parents[1] / "verification" / "stability" / "disk_box.toml"
    sc = tomllib.loads(box.read_text())
    c = 3.0 * sc["fluid"]["nu"] / ((sc["collision"]["lambda"] - 0.5) * sc["domain"]["h"])  # C = h/dt
    out = tmp_path / "out"
    r = run(lbde, "run", box, "--out", out, "--set", f"particles.0.velocity=[{0.09 * c!r}, 0.0]")
    assert r.returncode == 3, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "diverged" and "left the lattice" in s["failure"]["message"]
    assert isinstance(s["wall_time_s"], float) and s["wall_time_s"] > 0.0
