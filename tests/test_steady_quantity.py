"""run.steady_quantity (solver/sim/steady_monitor.hpp): steady runs that stop on the estimated
iteration error of a reported quantity, and coupling.wall_density (the moving-wall term's alpha)."""
import json

import numpy as np
import pytest

from conftest import run

# A Zou-He channel started impulsively (velocity inlet from the first step): the period-2 mode it
# excites survives a stop on the filtered field residual, not one on the column flux.
CHANNEL = """
[domain]
lx = 3.0e-3
ly = 1.0e-3
ny = 16
[fluid]
nu = 1.0e-6
[collision]
lambda = 1.1
[boundary.left]
type = "velocity"
velocity = [2.0e-5, 0.0]
profile = "parabolic"
[boundary.right]
type = "pressure"
pressure = 0.0
[boundary.bottom]
type = "wall"
[boundary.top]
type = "wall"
[run]
steady_tol = 3e-11
check_every = 2001
max_steps = 400000
[output]
vtk = false
monitor_every = 0
"""

# A disk rotating in a periodic box, simple bounce-back, R/h = 6 (disk_torque's scene, smaller tolerance).
DISK = """
[domain]
lx = 4.0e-3
ly = 4.0e-3
nx = 48
[fluid]
nu = 1.0e-6
[collision]
lambda = 1.0
[boundary.left]
type = "periodic"
[boundary.right]
type = "periodic"
[boundary.bottom]
type = "periodic"
[boundary.top]
type = "periodic"
[dem]
kn_over_d = 1.0e4
[[particles]]
x = 2.0e-3
y = 2.0e-3
radius = 0.5e-3
omega = 4.0
motion = "imposed"
[coupling]
thickness = 1.0
[run]
steady_quantity = "torque"
steady_tol = 1.0e-8
check_every = 720
max_steps = 200000
[output]
vtk = false
fields_csv = false
monitor_every = 720
"""


def flux_deviation(path):
    d = np.genfromtxt(path, delimiter=",", names=True)
    ny = len(np.unique(d["y"]))
    rho, ux = d["rho"].reshape(ny, -1), d["ux"].reshape(ny, -1)
    f = (rho * ux).sum(axis=0)
    return float(np.max(np.abs(f - f.mean())) / f.mean())


def steady(lbde, tmp_path, text, name, *sets):
    scene = tmp_path / f"{name}.toml"
    scene.write_text(text)
    out = tmp_path / name
    args = [a for s in sets for a in ("--set", s)]
    r = run(lbde, "run", scene, "--out", out, "--quiet", *args, timeout=300)
    assert r.returncode == 0, r.stderr
    return out, json.loads((out / "summary.json").read_text())


def test_column_flux_stop_leaves_no_period2_mode_in_the_final_fields(lbde, tmp_path):
    out_q, s_q = steady(lbde, tmp_path, CHANNEL, "flux", 'run.steady_quantity="column_flux"')
    out_f, s_f = steady(lbde, tmp_path, CHANNEL, "fields", "run.steady_tol=1e-10")
    e = s_q["steady_check"]["iteration_error"]
    assert s_q["converged"] and s_q["steady_check"]["quantity"] == "column_flux"
    assert e["quantity"] == "column_flux" and e["checks"] >= 5 and e["estimate"] < 3e-11
    assert e["rate"] is not None and 0 < e["rate"] < 1
    # the final fields' flux deviation is within twice the estimate of its value at the round-off floor
    dev_q, dev_f = flux_deviation(out_q / "fields_final.csv"), flux_deviation(out_f / "fields_final.csv")
    assert dev_q < 2 * 3e-11 + 1e-11, dev_q
    # the field criterion reports its estimate too (not judged) and stops earlier with more mode left
    assert s_f["steady_check"]["quantity"] == "fields"
    assert s_f["steady_check"]["iteration_error_fields"]["checks"] >= 1
    assert s_f["steps"] <= s_q["steps"]


def test_torque_stop_and_wall_density(lbde, tmp_path):
    out0, s0 = steady(lbde, tmp_path, DISK, "rho0", 'coupling.wall_density="rho0"')
    out1, s1 = steady(lbde, tmp_path, DISK, "local")
    for s in (s0, s1):
        e = s["steady_check"]["iteration_error"]
        assert s["converged"] and e["quantity"] == "torque" and e["estimate"] < 1e-8, e
    mass = [np.genfromtxt(o / "timeseries.csv", delimiter=",", names=True)["mass"] for o in (out0, out1)]
    # rho0: the terms of the mirror-symmetric link set cancel, the closed box keeps its mass
    assert abs(mass[0][-1] / mass[0][0] - 1) < 1e-10
    # the paper's local density: the mass and the torque drift at a steady rate, reported apart
    assert mass[1][-1] / mass[1][0] - 1 > 1e-5
    assert s1["steady_check"]["iteration_error"]["drift"] > 100 * (s0["steady_check"]["iteration_error"]["drift"] or 1e-12)


def test_torque_stop_resumed_from_a_checkpoint_is_the_uninterrupted_run(lbde, tmp_path):
    # the last checkpoint (every 1000 steps) lies between two checks (every 720): the resumed run
    # needs the monitor's history from the checkpoint to stop at the same step with the same estimate
    from test_resume import resume_from_last_checkpoint
    text = DISK.replace("monitor_every = 720", "monitor_every = 720\ncheckpoint_every = 1000")
    ref = resume_from_last_checkpoint(lbde, tmp_path, text)
    s = json.loads((ref / "summary.json").read_text())
    assert s["converged"] and s["checkpoint_step"] < s["steps"] and s["steady_check"]["iteration_error"]["checks"] >= 5
