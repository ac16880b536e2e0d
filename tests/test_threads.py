"""One thread setting for the whole process: `--threads N`, else run.threads, else OMP_NUM_THREADS,
else the machine, decided before anything is built and obeyed by every parallel region (the
lattice sweep, the disk links, the DE engine's sessions); summary.json states it and where it came
from. A run with one thread uses one core: CPU time over wall time (getrusage of the child) at
most 1.05, and never more than one thread in the process (sampled from /proc while it runs).
Not a timing assertion: the ratio holds on a loaded machine as on a quiet one."""
import json
import os
import subprocess
import time

import numpy as np
import pytest

from conftest import run

N_SIDE = 24  # 576 disks: nine blocks of the DE engine's parallel passes (dem/parallel.hpp)
R = 2.5e-4   # m
BOX = 2.4 * R * N_SIDE

DEM_SCENE = f"""
[domain]
lx = {BOX!r}
ly = {BOX!r}
[dem]
density = 2650.0
kn_over_d = 150.0e6
ks_over_kn = 0.0
friction_deg = 0.0
restitution = 1.0
particles_csv = "gas.csv"
[[walls]]
point = [0.0, 0.0]
normal = [0.0, 1.0]
[[walls]]
point = [0.0, {BOX!r}]
normal = [0.0, -1.0]
[[walls]]
point = [0.0, 0.0]
normal = [1.0, 0.0]
[[walls]]
point = [{BOX!r}, 0.0]
normal = [-1.0, 0.0]
[run]
steps = 4000
[output]
vtk = false
monitor_every = 1000
"""

# The same disks held fixed in a channel, the fluid driven by a pressure drop: every lattice and
# link region, and the DE engine stepping the fixed disks' sub-steps.
COUPLED_SCENE = f"""
[domain]
lx = {BOX!r}
ly = {BOX!r}
h = {R / 5!r}
[fluid]
nu = 1.0e-6
[collision]
lambda = 0.8
[boundary.left]
type = "pressure"
pressure = 0.01
[boundary.right]
type = "pressure"
pressure = 0.0
[boundary.bottom]
type = "wall"
[boundary.top]
type = "wall"
[dem]
density = 2650.0
kn_over_d = 150.0e6
particles_csv = "gas.csv"
[coupling]
radius_factor = 0.8
substeps = 4
[run]
steps = 60
[output]
vtk = false
fields_csv = false
monitor_every = 20
"""


def write_disks(folder, moving: bool):
    rng = np.random.default_rng(7)
    c = (np.arange(N_SIDE) + 0.5) * (BOX / N_SIDE)
    x, y = np.meshgrid(c, c)
    v = rng.uniform(-0.05, 0.05, (2, x.size)) if moving else np.zeros((2, x.size))
    rows = ["x,y,radius,vx,vy" + ("" if moving else ",motion")]
    for k in range(x.size):
        rows.append(f"{x.flat[k]!r},{y.flat[k]!r},{R!r},{v[0, k]!r},{v[1, k]!r}" + ("" if moving else ",fixed"))
    (folder / "gas.csv").write_text("\n".join(rows) + "\n")


def scene(tmp_path, kind):
    write_disks(tmp_path, moving=kind == "dem")
    path = tmp_path / f"{kind}.toml"
    path.write_text(DEM_SCENE if kind == "dem" else COUPLED_SCENE)
    return path


def measured_run(cmd, env=None):
    """Runs cmd; returns (exit status, CPU seconds / wall seconds, most threads seen at once)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    most = 0
    while True:
        pid, status, ru = os.wait4(proc.pid, os.WNOHANG)  # the child's own rusage once it ended
        if pid == proc.pid:
            break
        try:
            most = max(most, len(os.listdir(f"/proc/{proc.pid}/task")))
        except FileNotFoundError:
            pass
        time.sleep(0.01)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    return proc.returncode, (ru.ru_utime + ru.ru_stime) / wall, most


@pytest.mark.parametrize("kind", ["dem", "coupled"])
def test_one_thread_uses_one_core(lbde, tmp_path, kind):
    path = scene(tmp_path, kind)
    out = tmp_path / "out"
    rc, cpu_share, most = measured_run([lbde, "run", str(path), "--out", str(out), "--threads", "1", "--quiet"])
    assert rc == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["threads"] == 1 and s["threads_from"] == "--threads"
    assert most == 1, f"{most} threads in a --threads 1 run"
    assert cpu_share <= 1.05, f"CPU time / wall time = {cpu_share:.2f} with --threads 1"


def test_thread_setting_precedence(lbde, tmp_path):
    path = scene(tmp_path, "dem")
    base = ["run", path, "--set", "run.steps=10", "--quiet"]

    def threads(extra, env_threads=None, out="o"):
        env = dict(os.environ)
        env.pop("OMP_NUM_THREADS", None)
        if env_threads:
            env["OMP_NUM_THREADS"] = env_threads
        r = subprocess.run([lbde, *map(str, base), "--out", str(tmp_path / out), *extra], env=env,
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        s = json.loads((tmp_path / out / "summary.json").read_text())
        return s["threads"], s["threads_from"]

    assert threads([], "1") == (1, "OMP_NUM_THREADS")
    assert threads(["--set", "run.threads=2"], "1") == (2, "run.threads")
    assert threads(["--set", "run.threads=2", "--threads", "1"], "3") == (1, "--threads")
    n, source = threads([])
    assert source == "machine" and n == len(os.sched_getaffinity(0))


def test_results_do_not_depend_on_the_thread_count(lbde, tmp_path):
    path = scene(tmp_path, "dem")
    finals = []
    for t in (1, 2):
        out = tmp_path / f"t{t}"
        r = run(lbde, "run", path, "--out", out, "--threads", t, "--set", "run.steps=500", "--quiet")
        assert r.returncode == 0, r.stderr
        finals.append((out / "particles_final.csv").read_bytes())
    assert finals[0] == finals[1]


def test_fewer_threads_while_other_processes_hold_the_cpus(lbde, tmp_path):
    """With every CPU but one held by a busy process, a run of two threads goes down to one
    (summary.json: threads_governor) and gives the bits of a one-thread run."""
    cpus = len(os.sched_getaffinity(0))
    path = scene(tmp_path, "dem")
    hogs = [subprocess.Popen(["/usr/bin/python3", "-c", "while True: pass"]) for _ in range(max(1, cpus - 1))]
    try:
        time.sleep(0.3)
        out = tmp_path / "busy"
        r = run(lbde, "run", path, "--out", out, "--threads", 2, "--set", "run.steps=20000", "--quiet")
    finally:
        for h in hogs:
            h.kill()
            h.wait()
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    gov = s["threads_governor"]
    assert s["threads"] == 2 and gov["fewest_threads"] == 1 and gov["reductions"] >= 1, gov
    assert gov["steps_with_fewer_threads"] > 0
    one = tmp_path / "one"
    r = run(lbde, "run", path, "--out", one, "--threads", 1, "--set", "run.steps=20000", "--quiet")
    assert r.returncode == 0, r.stderr
    assert (out / "particles_final.csv").read_bytes() == (one / "particles_final.csv").read_bytes()
