"""run.stop_when_empty: a run ends at the first step after which no free disk is left, and says so.

Two disks fall under gravity into a sink region; with the key the run stops at the step the second
one is removed (summary.json emptied = true, fewer steps than asked for, the same removal times as
the run without the key); a fixed disk does not keep the run alive. A scene without discrete
elements refuses the key (tests/test_bad_input.py).
"""
import json

from conftest import run

DEM = """[domain]
lx = 0.02
ly = 0.02
[dem]
density = 2650.0
kn_over_d = 1.0e6
gravity = [0.0, -9.81]
dt = 2.0e-5
[[particles]]
x = 0.005
y = 0.010
radius = 1.0e-3
[[particles]]
x = 0.012
y = 0.015
radius = 1.0e-3
[[particles]]
x = 0.018
y = 0.018
radius = 1.0e-3
motion = "fixed"
[[sinks]]
min = [0.0, -0.01]
max = [0.02, 0.004]
[run]
time = 0.1
[output]
monitor_every = 10
"""

def _run(lbde, tmp_path, name, *sets):
    scene = tmp_path / "dem.toml"
    scene.write_text(DEM)
    out = tmp_path / name
    args = ["run", scene, "--out", out, "--quiet"]
    for s in sets:
        args += ["--set", s]
    r = run(lbde, *args)
    assert r.returncode == 0, r.stderr
    return json.loads((out / "summary.json").read_text()), (out / "removed.csv").read_text().splitlines()


def test_run_ends_when_the_last_free_disk_leaves(lbde, tmp_path):
    full, removed_full = _run(lbde, tmp_path, "full")
    stop, removed_stop = _run(lbde, tmp_path, "stop", "run.stop_when_empty=true")
    assert "emptied" not in full  # the key not given: the summary does not speak of it
    assert len(removed_full) == 3 and removed_full == removed_stop  # header + both free disks, same steps
    assert stop["emptied"] is True
    last_removal_step = int(removed_stop[-1].split(",")[0])
    assert stop["steps"] == last_removal_step < full["steps"]


def test_run_that_keeps_a_free_disk_runs_to_its_end(lbde, tmp_path):
    # the sink reaches only the first disk: the second falls past it, free, and the run goes to run.time
    narrow = "sinks.0.max=[0.008, 0.004]"
    stop, removed = _run(lbde, tmp_path, "stay", "run.stop_when_empty=true", narrow)
    full, _ = _run(lbde, tmp_path, "stay_full", narrow)
    assert stop["emptied"] is False
    assert stop["steps"] == full["steps"] and len(removed) == 2

