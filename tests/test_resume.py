"""Checkpoint and resume: a run stopped by SIGKILL, SIGTERM or SIGINT and resumed with --resume ends
with outputs bitwise equal to an uninterrupted run's (every file; summary.json but its wall times).
Coupled scene with free bonded disks whose bonds break (and a sink, which no disk reaches); a fluid-only steady run with
output.mean_last; a DEM-only run. 1 and 2 threads."""
import json
import os
import signal
import subprocess
import time

import pytest

from conftest import run

H = 1.0e-4

COUPLED = """# tests/test_resume.py: 120 x 80 lattice (disk radius 5 h); 20 disks bonded at the start, the last
# column fixed, pushed by a pressure drop (fluid Mach < 0.04, disks < 0.01 C) until most bonds break.
[domain]
lx = 6.0e-3
ly = 4.0e-3
h = 5.0e-5
[fluid]
nu = 1.0e-6
rho0 = 1000.0
[collision]
model = "bgk"
lambda = 0.8
[boundary.left]
type = "pressure"
pressure = 0.15
[boundary.right]
type = "pressure"
pressure = 0.0
[boundary.bottom]
type = "wall"
[boundary.top]
type = "wall"
[dem]
density = 1500.0
kn_over_d = 1.0e5
cn_over_d = -2.0e-5
cs_over_d = 2.0e-5
bond_at_start = true
bond_tolerance = 1.0e-7
[coupling]
radius_factor = 0.9
[run]
steps = 1500
divergence_every = 50
[output]
monitor_every = 10
particle_series_every = 20
contacts_every = 50
forces_every = 25
vtk_every = 100
particles_every = 100
fields_csv_every = 150
checkpoint_every = 73
[[sinks]]
min = [5.0e-3, 0.0]
max = [6.0e-3, 4.0e-3]
""" + "".join(
    f'[[particles]]\nx = {2.0e-3 + c * 5.0e-4!r}\ny = {1.0e-3 + k * 5.0e-4!r}\nradius = 2.5e-4\n'
    f'motion = "{"fixed" if c == 4 else "free"}"\n'
    for c in range(5) for k in range(4))

# The same on a 150 x 110 lattice (16500 nodes: the LB sweep runs on several threads from 16384 nodes).
COUPLED_FINE = COUPLED.replace("h = 5.0e-5", "h = 4.0e-5", 1).replace("ly = 4.0e-3", "ly = 4.4e-3", 1).replace(
    "steps = 1500", "steps = 600", 1)

FLUID = """# tests/test_resume.py: pressure-driven channel, steady-state test and a mean over the last steps.
[domain]
lx = 2.0e-2
ly = 1.0e-2
h = 1.0e-4
[fluid]
nu = 1.0e-6
[collision]
lambda = 0.8
[boundary.left]
type = "pressure"
pressure = 0.02
[boundary.right]
type = "pressure"
pressure = 0.0
[boundary.bottom]
type = "wall"
[boundary.top]
type = "wall"
[run]
steady_tol = 1.0e-14
check_every = 30
max_steps = 1500
[output]
monitor_every = 20
vtk_every = 500
fields_csv = true
mean_last = 100
checkpoint_every = 40
"""

DEM = """# tests/test_resume.py: a bonded column of disks falling on a wall under gravity.
[domain]
lx = 1.0e-2
ly = 1.0e-2
[dem]
density = 2650.0
kn_over_d = 1.0e7
cn_over_d = -1.0e-3
cs_over_d = 1.0e-3
restitution = 0.5
gravity = [0.0, -9.81]
bond_at_start = true
bond_tolerance = 1.0e-7
[run]
steps = 3000
[output]
monitor_every = 50
particle_series_every = 100
contacts_every = 500
particles_every = 1000
checkpoint_every = 700
[[walls]]
point = [0.0, 0.0]
normal = [0.0, 1.0]
""" + "".join(
    f'[[particles]]\nx = {3.0e-3 + c * 1.0e-3 + 1.0e-4 * k!r}\ny = {6.0e-4 + k * 1.0e-3!r}\nradius = 5.0e-4\n'
    for c in range(3) for k in range(3))

APPENDED = ("timeseries.csv", "particles_series.csv", "contacts.csv", "hydro_forces.csv", "bond_breaks.csv",
            "removed.csv")
# summary.json keys that legitimately differ: wall-clock figures and the checkpoint bookkeeping.
WALL_KEYS = {"wall_time_s", "step_time_s", "step_parts_s", "steps_per_s", "mlups", "dem_disk_steps_per_s",
             "resumed_from_step", "checkpoint_step", "step_parts_ms_per_step",
             "threads_governor"}  # wall-clock figures, and the threads the machine left the run


def env_threads(threads):
    env = dict(os.environ)
    env["OMP_NUM_THREADS"] = str(threads)
    env["OMP_WAIT_POLICY"] = "passive"  # no spinning on a shared machine; results do not depend on it
    return env


def lbde_run(lbde, scene, out, *extra, threads=1):
    r = subprocess.run([lbde, "run", str(scene), "--out", str(out), "--quiet", "--threads", str(threads), *extra],
                       capture_output=True, text=True, timeout=120, env=env_threads(threads))
    return r


def stopped_run(lbde, scene, out, sig, threads=1):
    """Starts a run, sends `sig` once a checkpoint exists and some steps later; returns its exit status."""
    p = subprocess.Popen([lbde, "run", str(scene), "--out", str(out), "--quiet", "--threads", str(threads)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env_threads(threads))
    ckpt = out / "checkpoint.bin"
    t0 = time.monotonic()
    while not ckpt.exists() and p.poll() is None and time.monotonic() - t0 < 60:
        time.sleep(0.002)
    time.sleep(0.05)  # rows beyond the checkpoint, which the resume must cut off
    p.send_signal(sig)
    _, err = p.communicate(timeout=60)
    return p.returncode, err.decode()


def outputs(out):
    return sorted(f for f in os.listdir(out) if f not in ("checkpoint.bin", "summary.json"))


def summary_numbers(out, ignore=()):
    s = json.loads((out / "summary.json").read_text())
    return {k: v for k, v in s.items() if k not in WALL_KEYS and k not in ignore}


def assert_same_outputs(ref, other, ignore=()):
    assert outputs(ref) == outputs(other)
    for f in outputs(ref):
        a, b = (ref / f).read_bytes(), (other / f).read_bytes()
        assert a == b, f"{f} differs ({len(a)} vs {len(b)} bytes)"
    assert summary_numbers(ref, ignore) == summary_numbers(other, ignore)


@pytest.fixture(scope="module")
def coupled(tmp_path_factory):
    d = tmp_path_factory.mktemp("coupled")
    (d / "coarse.toml").write_text(COUPLED)
    (d / "fine.toml").write_text(COUPLED_FINE)
    return d


# (scene, threads) of the stop-and-resume cases
CASES = [("coarse", 1), ("fine", 2)]


@pytest.fixture(scope="module")
def reference(lbde, coupled):
    """The uninterrupted coupled runs: coarse on 1 thread, fine on 1 and on 2 threads."""
    refs = {}
    for scene, threads in [("coarse", 1), ("fine", 1), ("fine", 2)]:
        out = coupled / f"ref_{scene}_{threads}"
        r = lbde_run(lbde, coupled / f"{scene}.toml", out, threads=threads)
        assert r.returncode == 0, r.stderr
        refs[scene, threads] = out
    return refs


@pytest.mark.parametrize("scene,nbonds", [("coarse", 31), ("fine", 31)])
def test_reference_breaks_bonds(reference, scene, nbonds):
    s = json.loads((reference[scene, 1] / "summary.json").read_text())
    assert s["status"] == "ok" and s["kind"] == "coupled" and s["dem"]["bonds_created"] == nbonds
    broken = s["dem_final"]["bonds_broken_tensile"] + s["dem_final"]["bonds_broken_shear"]
    assert 3 <= broken < nbonds, "some bonds, not all, must break for the test to mean much"
    assert (reference[scene, 1] / "bond_breaks.csv").read_text().count("\n") > 3


def test_one_and_two_threads_give_identical_outputs(reference):
    s = json.loads((reference["fine", 2] / "summary.json").read_text())
    assert s["threads"] == 2 and s["lattice"]["nx"] * s["lattice"]["ny"] >= 16384
    assert_same_outputs(reference["fine", 1], reference["fine", 2], ignore={"threads"})


@pytest.mark.parametrize("case", CASES, ids=[f"{c}-{t}thread" for c, t in CASES])
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM, signal.SIGINT], ids=["KILL", "TERM", "INT"])
def test_stopped_and_resumed_coupled_run_is_bitwise_equal(lbde, coupled, reference, sig, case):
    scene, threads = case
    out = coupled / f"stop_{sig.name}_{scene}_{threads}"
    rc, err = stopped_run(lbde, coupled / f"{scene}.toml", out, sig, threads)
    ref = reference[case]
    if sig == signal.SIGKILL:
        assert rc == -signal.SIGKILL, f"the run ended before it was killed (status {rc}): {err}"
        assert json.loads((out / "summary.json").read_text())["status"] == "running"
        cut = (out / "timeseries.csv").read_bytes()
        assert (ref / "timeseries.csv").read_bytes().startswith(cut)  # rows up to the last flush
        for f in APPENDED:  # what a SIGKILL in the middle of a row would leave
            (out / f).write_bytes((out / f).read_bytes() + b"1499,0.14")
    else:
        assert rc == 4, f"expected the interrupted status 4, got {rc}: {err}"
        s = json.loads((out / "summary.json").read_text())
        assert s["status"] == "interrupted" and s["checkpoint_step"] == s["steps"]
    assert (out / "timeseries.csv").read_bytes() != (ref / "timeseries.csv").read_bytes()
    r = lbde_run(lbde, coupled / f"{scene}.toml", out, "--resume", threads=threads)
    assert r.returncode == 0, r.stderr
    assert_same_outputs(ref, out)
    assert json.loads((out / "summary.json").read_text())["resumed_from_step"] > 0


def test_resume_refuses_another_scene(lbde, coupled, reference):
    out = coupled / "other"
    rc, _ = stopped_run(lbde, coupled / "coarse.toml", out, signal.SIGTERM)
    assert rc == 4
    before = {f: (out / f).read_bytes() for f in outputs(out)}
    r = lbde_run(lbde, coupled / "coarse.toml", out, "--resume", "--set", "dem.kn_over_d=2e5")
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "checkpoint.bin: dem.kn_over_d:" in r.stderr and "another scene" in r.stderr
    assert before == {f: (out / f).read_bytes() for f in outputs(out)}, "a refused resume must not touch outputs"
    # the checkpoint cadence and the thread count may change
    r = lbde_run(lbde, coupled / "coarse.toml", out, "--resume", "--set", "output.checkpoint_every=70", threads=2)
    assert r.returncode == 0, r.stderr


def test_resume_without_checkpoint_is_bad_input(lbde, tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text(COUPLED)
    r = run(lbde, "run", scene, "--out", tmp_path / "none", "--resume", "--quiet")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "checkpoint.bin: no checkpoint" in r.stderr


def test_corrupt_checkpoint_is_refused(lbde, coupled, reference):
    out = coupled / "corrupt"
    rc, _ = stopped_run(lbde, coupled / "coarse.toml", out, signal.SIGTERM)
    assert rc == 4
    data = bytearray((out / "checkpoint.bin").read_bytes())
    data[len(data) // 2] ^= 0xFF
    (out / "checkpoint.bin").write_bytes(bytes(data))
    r = lbde_run(lbde, coupled / "coarse.toml", out, "--resume")
    assert r.returncode == 2 and "checksum" in r.stderr


def resume_from_last_checkpoint(lbde, tmp_path, text):
    """A finished run resumed from its last checkpoint rewrites its outputs identically."""
    scene = tmp_path / "s.toml"
    scene.write_text(text)
    ref, out = tmp_path / "ref", tmp_path / "out"
    for d in (ref, out):
        r = lbde_run(lbde, scene, d)
        assert r.returncode == 0, r.stderr
    for f in APPENDED:  # rows past the checkpoint, which the resume must cut off
        if (out / f).exists():
            (out / f).write_bytes((out / f).read_bytes() + b"junk\n")
    (out / "fields_mean.csv").unlink(missing_ok=True)
    r = lbde_run(lbde, scene, out, "--resume")
    assert r.returncode == 0, r.stderr
    assert_same_outputs(ref, out)
    return ref


def test_fluid_only_resume_in_the_mean_phase(lbde, tmp_path):
    ref = resume_from_last_checkpoint(lbde, tmp_path, FLUID)
    s = json.loads((ref / "summary.json").read_text())
    assert s["kind"] == "fluid" and s["steps"] == 1500 and s["checkpoint_step"] > 1500  # in the mean phase
    assert (ref / "fields_mean.csv").exists()


def test_fluid_only_stopped_and_resumed(lbde, tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text(FLUID.replace("max_steps = 1500", "max_steps = 3000"))
    ref, out = tmp_path / "ref", tmp_path / "out"
    assert lbde_run(lbde, scene, ref).returncode == 0
    rc, err = stopped_run(lbde, scene, out, signal.SIGTERM)
    assert rc == 4, err
    r = lbde_run(lbde, scene, out, "--resume")
    assert r.returncode == 0, r.stderr
    assert_same_outputs(ref, out)


def test_dem_only_resume(lbde, tmp_path):
    ref = resume_from_last_checkpoint(lbde, tmp_path, DEM)
    s = json.loads((ref / "summary.json").read_text())
    assert s["kind"] == "dem" and s["checkpoint_step"] == 2800


@pytest.mark.parametrize("max_steps,phase", [(910, 29), (940, 28)])
def test_steady_check_resumes_between_its_two_previous_fields(lbde, tmp_path, max_steps, phase):
    # The steady check at step 30 k reads the fields of steps 30 k - 1 and 30 k - 2 (run.steady_tol's
    # filter): the last checkpoint (every 29 steps) falls on one of those, and the residual of the
    # check after the resume must be the uninterrupted run's.
    text = (FLUID.replace("max_steps = 1500", f"max_steps = {max_steps}").replace("mean_last = 100", "mean_last = 0")
            .replace("checkpoint_every = 40", "checkpoint_every = 29"))
    ref = resume_from_last_checkpoint(lbde, tmp_path, text)
    s = json.loads((ref / "summary.json").read_text())
    assert s["checkpoint_step"] % 30 == phase and s["steps"] == max_steps
    assert s["residual"] is not None and s["steady_check"]["period2_amplitude"] is not None
