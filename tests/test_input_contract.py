"""The input contract (issue 17): memory checked before allocation, refusals that name the key the
user got wrong, DEM-only initial states the engine cannot step, the overlap limit and the LAMMPS
converter, steady runs through the lattice's period-2 mode, summary.json's residual and Reynolds
length, and the numbered field files. Every refusal: exit status 2, one line naming the file and the
key, nothing written."""
import json
import math
import pathlib
import resource
import subprocess
import sys

import pytest

from conftest import ROOT, run
from test_bad_input import GOOD

CONVERTER = ROOT / "solver" / "scene" / "tools" / "lammps_to_particles.py"

DEM = """
[domain]
lx = 0.1
ly = 0.1
[dem]
kn_over_d = 1e6
[[particles]]
x = 0.05
y = 0.05
radius = 0.01
[[walls]]
point = [0.0, 0.0]
normal = [0.0, 1.0]
[run]
steps = 10
[output]
vtk = false
"""

# The Zou-He channel: velocity inlet, pressure outlet, walls, 150 x 23 nodes, from rest.
CHANNEL = """
[domain]
lx = 1.5e-2
ly = 2.3e-3
nx = 150
[fluid]
nu = 1.0e-6
[collision]
lambda = 0.8
[boundary.left]
type = "velocity"
velocity = [1.0e-3, 0.0]
[boundary.right]
type = "pressure"
pressure = 0.0
[boundary.bottom]
type = "wall"
[boundary.top]
type = "wall"
[run]
steady_tol = 1e-11
max_steps = 100000
[output]
vtk = false
monitor_every = 0
"""

# A fixed disk (diameter 2 mm, 8 nodes across) in a periodic box of 1 cm with a uniform flow of 1 mm/s:
# Re = U D / nu = 2 (with ly, 10).
DISK = """
[domain]
lx = 1.0e-2
ly = 1.0e-2
nx = 40
[fluid]
nu = 1.0e-6
velocity = [1.0e-3, 0.0]
[collision]
lambda = 0.8
[boundary.left]
type = "periodic"
[boundary.right]
type = "periodic"
[boundary.bottom]
type = "periodic"
[boundary.top]
type = "periodic"
[dem]
kn_over_d = 1e6
[[particles]]
x = 5.0e-3
y = 5.0e-3
radius = 1.0e-3
motion = "fixed"
[run]
steps = 2
[output]
vtk = false
"""


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def refused(r, scene, key):
    """Exit status 2 and one line naming the scene file and the key."""
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    assert len(lines) == 1, r.stderr
    assert str(scene) in lines[0], lines[0]
    assert f"key '{key}'" in lines[0], lines[0]
    return lines[0]


def run_limited(lbde, *args, address_space=None):
    """lbde under a soft address-space limit (what `ulimit -v` sets)."""
    def limit():
        if address_space is not None:
            resource.setrlimit(resource.RLIMIT_AS, (address_space, resource.RLIM_INFINITY))
    return subprocess.run([lbde, *map(str, args)], capture_output=True, text=True, timeout=120, preexec_fn=limit)


def mem_available():
    for line in pathlib.Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemAvailable:"):
            return int(line.split()[1]) * 1024
    pytest.skip("no MemAvailable in /proc/meminfo")


# --- 1. memory before allocation ---------------------------------------------------------------

def test_lattice_larger_than_available_memory_is_refused(lbde, tmp_path):
    avail = mem_available()
    # Populations alone (72 bytes per node) four times what is available; the address-space limit of
    # twice that keeps a solver without the check from touching the machine's memory (bad_alloc).
    n = int(math.sqrt(4 * avail / 72)) + 1
    scene = write(tmp_path, "big.toml", GOOD.replace("ny = 8", f"nx = {n}").replace("lx = 2.0e-3", "lx = 1.0e-3"))
    out = tmp_path / "out"
    r = run_limited(lbde, "run", scene, "--out", out, address_space=2 * avail)
    line = refused(r, scene, "domain.nx")
    assert f"{n} x {n} nodes" in line and "bytes" in line and "MemAvailable" in line, line
    assert not out.exists()  # nothing written, not even the folder


def test_address_space_limit_lowers_the_available_memory(lbde, tmp_path):
    limit = 1 << 30  # ulimit -v 1048576
    big = write(tmp_path, "big.toml", GOOD.replace("ny = 8", "h = 2.5e-7"))  # 8000 x 4000 nodes: > 2.3 GB
    r = run_limited(lbde, "run", big, "--out", tmp_path / "o1", address_space=limit)
    line = refused(r, big, "domain.h")
    assert "RLIMIT_AS" in line and "8000 x 4000 nodes" in line, line
    r = run_limited(lbde, "info", big, address_space=limit)
    refused(r, big, "domain.h")
    small = write(tmp_path, "small.toml", GOOD)  # the same limit leaves room for a small scene
    r = run_limited(lbde, "run", small, "--out", tmp_path / "o2", "--quiet", address_space=limit)
    assert r.returncode == 0, r.stderr


def test_info_prints_the_memory_estimate(lbde, tmp_path):
    scene = write(tmp_path, "s.toml", GOOD)
    r = run(lbde, "info", scene)
    assert r.returncode == 0, r.stderr
    line = next(l for l in r.stdout.splitlines() if l.startswith("memory estimate"))
    assert "available" in line and "bytes" in line, line
    assert "populations" in r.stdout


# --- 2. messages that blame the right key ------------------------------------------------------

REFUSALS = [
    ("lambda_huge", GOOD.replace("lambda = 0.9", "lambda = 1e300"), "collision.lambda", "floating-point range"),
    ("nx_oversized", GOOD.replace("ny = 8", "nx = 1000000"), "domain.nx", "too large"),
    ("h_oversized", GOOD.replace("ny = 8", "h = 1e-9"), "domain.h", "more than 1e6"),
    ("nu_table", GOOD.replace("nu = 1.0e-6", "nu = { a = 1.0 }"), "fluid.nu", "got a table"),
    ("nu_table_header", GOOD.replace("nu = 1.0e-6", "[fluid.nu]\na = 1.0"), "fluid.nu", "got a table"),
    ("dem_density_tiny", DEM.replace("kn_over_d = 1e6", "kn_over_d = 1e6\ndensity = 1e-300"), "dem.density",
     "density 1e-300"),
    ("particle_density_tiny", DEM.replace("radius = 0.01", "radius = 0.01\ndensity = 1e-310"),
     "particles.0.density", "outside the floating-point range"),
]


@pytest.mark.parametrize("name,text,key,words", REFUSALS, ids=[c[0] for c in REFUSALS])
def test_refusal_names_the_key(lbde, tmp_path, name, text, key, words):
    scene = write(tmp_path, f"{name}.toml", text)
    out = tmp_path / "out"
    line = refused(run(lbde, "run", scene, "--out", out), scene, key)
    assert words in line, line
    assert not (out / "summary.json").exists()


def test_particle_csv_that_is_a_directory(lbde, tmp_path):
    (tmp_path / "packing").mkdir()
    scene = write(tmp_path, "s.toml", DEM.replace("kn_over_d = 1e6", 'kn_over_d = 1e6\nparticles_csv = "packing"'))
    line = refused(run(lbde, "run", scene, "--out", tmp_path / "o"), scene, "dem.particles_csv")
    assert "is a directory" in line, line
    scene = write(tmp_path, "t.toml", DEM.replace("kn_over_d = 1e6", 'kn_over_d = 1e6\nparticles_csv = "nothing.csv"'))
    line = refused(run(lbde, "run", scene, "--out", tmp_path / "o"), scene, "dem.particles_csv")
    assert "no such file" in line, line


# --- 3. DEM-only initial states -----------------------------------------------------------------

@pytest.mark.parametrize("edit,key,words", [
    (("radius = 0.01", "radius = 0.01\nvelocity = [1.0e3, 0.0]"), "particles.0.velocity", "of its radius"),
    (("radius = 0.01", "radius = 0.01\nomega = 1.0e3"), "particles.0.omega", "of its radius"),
    (("radius = 0.01", "radius = 0.06"), "particles.0.radius", "larger than the domain"),
], ids=["velocity", "omega", "radius"])
def test_dem_only_initial_state_is_refused(lbde, tmp_path, edit, key, words):
    scene = write(tmp_path, "s.toml", DEM.replace(*edit).replace("y = 0.05", "y = 0.07"))
    out = tmp_path / "out"
    line = refused(run(lbde, "run", scene, "--out", out), scene, key)
    assert words in line, line
    assert not out.exists()


def test_dem_only_initial_speed_from_csv_names_the_row(lbde, tmp_path):
    (tmp_path / "p.csv").write_text("x,y,radius,vx,vy\n0.05,0.05,0.01,0,0\n0.02,0.05,0.005,-800,0\n")
    text = DEM.replace("kn_over_d = 1e6", 'kn_over_d = 1e6\nparticles_csv = "p.csv"')
    text = text.replace("[[particles]]\nx = 0.05\ny = 0.05\nradius = 0.01\n", "")
    scene = write(tmp_path, "s.toml", text)
    line = refused(run(lbde, "run", scene, "--out", tmp_path / "o"), scene, "dem.particles_csv")
    assert "p.csv:3" in line, line


def test_dem_only_slow_disk_still_runs(lbde, tmp_path):
    scene = write(tmp_path, "s.toml", DEM.replace("radius = 0.01", "radius = 0.01\nvelocity = [1.0, 0.0]"))
    r = run(lbde, "run", scene, "--out", tmp_path / "o", "--quiet")
    assert r.returncode == 0, r.stderr


# --- 4. --threads -3 ------------------------------------------------------------------------------

def test_bad_threads_is_one_line(lbde, tmp_path):
    scene = write(tmp_path, "s.toml", GOOD)
    r = run(lbde, "run", scene, "--out", tmp_path / "o", "--threads", "-3")
    assert r.returncode == 2
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and "--threads" in lines[0], r.stderr
    assert "usage" in run(lbde, "--help").stdout


# --- 5. overlap limit and the LAMMPS converter -------------------------------------------------

# Four disks of diameter 2 mm in a 10 mm x 8 mm box whose corner is at (-5, -4) mm; atoms 1 and 2
# overlap by 0.08 mm (8 % of the radius), with image flags; atom 4 is listed first.
LAMMPS_DATA = """LAMMPS data file written by the test (atom_style sphere)

4 atoms
1 atom types

-5.0e-3 5.0e-3 xlo xhi
-4.0e-3 4.0e-3 ylo yhi
-1.0e-3 1.0e-3 zlo zhi

Atoms # sphere

4 1 2.0e-3 2500.0 3.0e-3 2.0e-3 0.0 0 0 0
1 1 2.0e-3 2650.0 -2.0e-3 -1.0e-3 0.0 0 0 0
2 1 2.0e-3 2650.0 -0.08e-3 -1.0e-3 0.0 0 0 0
3 1 2.0e-3 2650.0 0.0 2.0e-3 0.0 0 0 0

Velocities

1 0.0 0.0 0.0 0.0 0.0 0.0
2 0.0 0.0 0.0 0.0 0.0 0.0
3 1.0e-3 0.0 0.0 0.0 0.0 2.0
4 0.0 -1.0e-3 0.0 0.0 0.0 0.0
"""

PACKED = """
[domain]
lx = 1.0e-2
ly = 8.0e-3
[dem]
kn_over_d = 1e6
particles_csv = "packing.csv"
[run]
steps = 5
[output]
vtk = false
"""


def convert(tmp_path, text, *extra):
    data = write(tmp_path, "packing.data", text)
    out = tmp_path / "packing.csv"
    r = subprocess.run([sys.executable, str(CONVERTER), str(data), "--out", str(out), *extra],
                       capture_output=True, text=True, timeout=60)
    return r, data, out


def test_lammps_converter_writes_a_particle_csv(tmp_path):
    r, _, out = convert(tmp_path, LAMMPS_DATA)
    assert r.returncode == 0, r.stderr
    assert "domain.lx = 0.01" in r.stderr
    rows = [l for l in out.read_text().splitlines() if l and not l.startswith("#")]
    assert rows[0] == "x,y,radius,density,vx,vy,omega"
    vals = [[float(v) for v in l.split(",")] for l in rows[1:]]
    assert len(vals) == 4
    assert vals[0] == pytest.approx([3.0e-3, 3.0e-3, 1.0e-3, 2650.0, 0.0, 0.0, 0.0])  # atom 1, shifted
    assert vals[2] == pytest.approx([5.0e-3, 6.0e-3, 1.0e-3, 2650.0, 1.0e-3, 0.0, 2.0])  # atom 3
    assert vals[3] == pytest.approx([8.0e-3, 6.0e-3, 1.0e-3, 2500.0, 0.0, -1.0e-3, 0.0])  # atom 4, by id


def test_overlap_limit_is_a_scene_key(lbde, tmp_path):
    r, _, _ = convert(tmp_path, LAMMPS_DATA)
    assert r.returncode == 0, r.stderr
    scene = write(tmp_path, "packed.toml", PACKED)
    line = refused(run(lbde, "run", scene, "--out", tmp_path / "o"), scene, "dem.particles_csv")
    assert "dem.max_initial_overlap" in line and "8 %" in line, line
    r = run(lbde, "run", scene, "--out", tmp_path / "o", "--quiet", "--set", "dem.max_initial_overlap=0.1")
    assert r.returncode == 0, r.stderr
    r = run(lbde, "run", scene, "--out", tmp_path / "o", "--set", "dem.max_initial_overlap=0.6")
    refused(r, scene, "dem.max_initial_overlap")


@pytest.mark.parametrize("edit,words", [
    (("4 1 2.0e-3 2500.0 3.0e-3 2.0e-3 0.0 0 0 0", "4 1 2.0e-3 3.0e-3 2.0e-3 0.0"), "packing.data:12"),
    (("Atoms # sphere", "Atoms # atomic"), "atom_style 'atomic'"),
    (("3 1 2.0e-3 2650.0 0.0 2.0e-3 0.0", "3 1 2.0e-3 2650.0 0.0 2.0e-3 1.0e-3"), "one plane"),
    (("4 atoms", "5 atoms"), "the header says 5 atoms"),
], ids=["columns", "style", "plane", "count"])
def test_lammps_converter_refuses_bad_files(tmp_path, edit, words):
    r, data, out = convert(tmp_path, LAMMPS_DATA.replace(*edit))
    assert r.returncode == 2, r.stderr
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and str(data) in lines[0] and words in lines[0], r.stderr
    assert not out.exists()


# --- 6. steady runs through the period-2 mode --------------------------------------------------

@pytest.mark.parametrize("check_every", [100, 101])
def test_zou_he_channel_reaches_steady_state(lbde, tmp_path, check_every):
    scene = write(tmp_path, "channel.toml", CHANNEL)
    out = tmp_path / "out"
    r = run(lbde, "run", scene, "--out", out, "--quiet", "--set", f"run.check_every={check_every}")
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["converged"] is True and s["steps"] < 100000, (s["steps"], s["residual"])
    assert s["residual"] < 1e-11
    # The period-2 mode is there (the filter removed it, the fields keep it), and summary.json says so.
    assert s["steady_check"]["period2_amplitude"] > 1e-5
    assert "u(t-1)" in s["steady_check"]["compares"]


def test_steady_tol_documents_the_period2_filter(lbde):
    keys = run(lbde, "keys").stdout
    row = next(l for l in keys.splitlines() if l.startswith("| `run.steady_tol`"))
    assert "period-2" in row and "u(t-2)" in row, row
    doc = (ROOT / "solver" / "scene" / "SCENE_KEYS.md").read_text()
    assert row in doc


# --- 7. summary.json: residual, Reynolds length -------------------------------------------------

def test_fixed_step_run_has_no_residual(lbde, tmp_path):
    scene = write(tmp_path, "s.toml", GOOD)
    assert run(lbde, "run", scene, "--out", tmp_path / "o", "--quiet").returncode == 0
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["residual"] is None and "steady_check" not in s


def test_reynolds_uses_the_disk_diameter(lbde, tmp_path):
    scene = write(tmp_path, "disk.toml", DISK)
    r = run(lbde, "run", scene, "--out", tmp_path / "o", "--quiet")
    assert r.returncode == 0, r.stderr
    lat = json.loads((tmp_path / "o" / "summary.json").read_text())["lattice"]
    assert lat["reynolds_length"] == pytest.approx(2.0e-3)
    assert "particles.0" in lat["reynolds_length_from"]
    assert lat["reynolds"] == pytest.approx(2.0)
    info = run(lbde, "info", scene).stdout
    assert "L = 0.002 m" in info
    scene = write(tmp_path, "s.toml", GOOD)  # a fluid-only scene keeps ly, and says so
    assert run(lbde, "run", scene, "--out", tmp_path / "p", "--quiet").returncode == 0
    lat = json.loads((tmp_path / "p" / "summary.json").read_text())["lattice"]
    assert lat["reynolds_length_from"] == "domain.ly" and lat["reynolds_length"] == pytest.approx(1.0e-3)


# --- 8. numbered field files as documented -------------------------------------------------------

def test_numbered_field_files_match_the_docs(lbde, tmp_path):
    scene = write(tmp_path, "s.toml", GOOD.replace("vtk = false", "vtk = false\nfields_csv_every = 2"))
    out = tmp_path / "o"
    assert run(lbde, "run", scene, "--out", out, "--quiet", "--set", "run.steps=4").returncode == 0
    names = sorted(p.name for p in out.glob("fields_*.csv"))
    assert "fields_000000002.csv" in names and "fields_final.csv" in names
    assert "fields_000000004.csv" not in names  # the final state is fields_final.csv only
    for doc in (run(lbde, "keys").stdout, (ROOT / "README.md").read_text()):
        assert "fields_000000050.csv" in doc and "fields_final.csv" in doc
