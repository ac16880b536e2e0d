"""Bad scene input: every malformed or inconsistent scene is answered by one line on stderr that
names the file, the key and the reason, with exit status 2, and leaves no summary.json that claims
success."""
import json

import pytest

from conftest import run

GOOD = """
[domain]
lx = 2.0e-3
ly = 1.0e-3
ny = 8
[fluid]
nu = 1.0e-6
[collision]
lambda = 0.9
[force]
acceleration = [1.0e-3, 0.0]
[boundary.left]
type = "periodic"
[boundary.right]
type = "periodic"
[boundary.bottom]
type = "wall"
[boundary.top]
type = "wall"
[run]
steps = 5
[output]
vtk = false
"""

# (name, edit of the good scene as (old, new) text replacements, text the one-line error must contain)
CASES = [
    ("unknown_key", [("nu = 1.0e-6", "nu = 1.0e-6\nviscosity = 2")], "key 'fluid.viscosity': unknown key"),
    ("unknown_table", [("[run]", "[runn]")], "key 'runn.steps': unknown key"),
    ("missing_nu", [("nu = 1.0e-6", "")], "key 'fluid.nu': missing"),
    ("missing_lambda", [("lambda = 0.9", "")], "key 'collision.lambda': missing"),
    ("missing_side", [('[boundary.top]\ntype = "wall"', "")], "key 'boundary.top.type': missing"),
    ("lambda_half", [("lambda = 0.9", "lambda = 0.5")], "key 'collision.lambda': must be > 1/2"),
    ("lambda_below_half", [("lambda = 0.9", "lambda = 0.3")], "key 'collision.lambda': must be > 1/2"),
    ("nu_string", [("nu = 1.0e-6", 'nu = "water"')], "key 'fluid.nu': expected a number, got a string"),
    ("nu_negative", [("nu = 1.0e-6", "nu = -1.0e-6")], "key 'fluid.nu': must be > 0"),
    ("nu_nan", [("nu = 1.0e-6", "nu = nan")], "key 'fluid.nu': must be finite"),
    ("lx_zero", [("lx = 2.0e-3", "lx = 0.0")], "key 'domain.lx': must be > 0"),
    ("ny_zero", [("ny = 8", "ny = 0")], "key 'domain.ny': must be in [1, 1e6]"),
    ("ny_float", [("ny = 8", "ny = 8.5")], "key 'domain.ny': expected an integer, got a float"),
    ("two_resolutions", [("ny = 8", "ny = 8\nh = 1e-4")], "exactly one of domain.h, domain.nx, domain.ny"),
    ("no_resolution", [("ny = 8", "")], "exactly one of domain.h, domain.nx, domain.ny"),
    ("fractional_cells", [("ny = 8", "h = 3e-4")], "is not a whole number of cells"),
    ("h_far_too_small", [("ny = 8", "h = 1e-80")], "cells: more than 1e6 along one side"),  # fuzz find: int overflow
    ("bad_model", [("lambda = 0.9", 'lambda = 0.9\nmodel = "mrt"')], "key 'collision.model': \"mrt\" is not one of"),
    ("bad_side_type", [('[boundary.top]\ntype = "wall"', '[boundary.top]\ntype = "slip"')], "key 'boundary.top.type': \"slip\" is not one of"),
    ("two_kinds_one_side", [('[boundary.top]\ntype = "wall"', '[boundary.top]\ntype = "wall"\npressure = 1.0')],
     "key 'boundary.top.pressure': not used"),
    ("periodic_unpaired", [('[boundary.right]\ntype = "periodic"', '[boundary.right]\ntype = "wall"')],
     "periodic needs the opposite side periodic too"),
    ("moving_wall_no_velocity", [('[boundary.top]\ntype = "wall"', '[boundary.top]\ntype = "moving_wall"')],
     "key 'boundary.top.velocity': missing"),
    ("moving_wall_normal", [('[boundary.top]\ntype = "wall"', '[boundary.top]\ntype = "moving_wall"\nvelocity = [0.0, 0.1]')],
     "its normal component must be 0"),
    ("velocity_bad_vector", [('[boundary.top]\ntype = "wall"', '[boundary.top]\ntype = "moving_wall"\nvelocity = [0.1]')],
     "key 'boundary.top.velocity': expected an array of two numbers"),
    ("pressure_missing_value", [('[boundary.left]\ntype = "periodic"', '[boundary.left]\ntype = "pressure"'),
                                ('[boundary.right]\ntype = "periodic"', '[boundary.right]\ntype = "pressure"\npressure = 0.0')],
     "key 'boundary.left.pressure': missing"),
    ("zou_he_corner", [('[boundary.left]\ntype = "periodic"', '[boundary.left]\ntype = "pressure"\npressure = 0.1'),
                       ('[boundary.right]\ntype = "periodic"', '[boundary.right]\ntype = "pressure"\npressure = 0.0'),
                       ('[boundary.bottom]\ntype = "wall"', '[boundary.bottom]\ntype = "velocity"\nvelocity = [0.0, 0.01]')],
     "meet at a corner"),
    ("two_run_lengths", [("steps = 5", "steps = 5\ntime = 1.0")], "exactly one of run.steps, run.time, run.steady_tol"),
    ("negative_steps", [("steps = 5", "steps = -5")], "key 'run.steps': must be >= 0"),
    ("bad_bool", [("vtk = false", 'vtk = "no"')], "key 'output.vtk': expected true or false"),
    ("syntax_error", [("lambda = 0.9", "lambda = = 0.9")], "TOML syntax error"),
    ("acceleration_inf", [("acceleration = [1.0e-3, 0.0]", "acceleration = [inf, 0.0]")], "key 'force.acceleration': must be finite"),
    ("stop_when_empty_without_dem", [("steps = 5", "steps = 5\nstop_when_empty = true")],
     "key 'run.stop_when_empty': the scene has no [dem] table"),
    # the adaptive LB step
    ("max_mach_above_one", [("steps = 5", "steps = 5\nmax_mach = 1.5")], "key 'run.max_mach': must be in [0, 1)"),
    ("max_mach_negative", [("steps = 5", "steps = 5\nmax_mach = -0.1")], "key 'run.max_mach': must be in [0, 1)"),
    ("mach_every_zero", [("steps = 5", "steps = 5\nmax_mach = 0.1\nmach_every = 0")], "key 'run.mach_every': must be >= 1"),
    ("dt_divisions_zero", [("steps = 5", "steps = 5\ndt_divisions = 0")], "key 'run.dt_divisions': must be in [1, 1e6]"),
    ("bound_and_schedule", [("steps = 5", "steps = 5\nmax_mach = 0.1\nstep_changes = [{time = 0.0, n = 1}]")],
     "key 'run.step_changes': give run.max_mach (an adaptive step) or run.step_changes"),
    ("step_change_n_zero", [("steps = 5", "steps = 5\nstep_changes = [{time = 0.0, n = 0}]")],
     "key 'run.step_changes.0.n': must be >= 1"),
    ("step_change_no_time", [("steps = 5", "steps = 5\nstep_changes = [{n = 1}]")],
     "key 'run.step_changes.0.time': missing"),
    ("step_changes_out_of_order", [("steps = 5", "steps = 5\nstep_changes = [{time = 1.0, n = 1}, {time = 0.5, n = 2}]")],
     "key 'run.step_changes.1.time': must be later than the change before it"),
    ("step_change_above_scene_step", [("steps = 5", "steps = 5\ndt_divisions = 4\nstep_changes = [{time = 0.0, n = 5}]")],
     "key 'run.step_changes.0.n': the LB step can be at most the scene's own, 4 units"),
]


def scene_text(edits):
    text = GOOD
    for old, new in edits:
        assert old in text, f"test bug: {old!r} not in the good scene"
        text = text.replace(old, new, 1)
    return text


def test_good_scene_runs(lbde, tmp_path):
    scene = tmp_path / "good.toml"
    scene.write_text(GOOD)
    r = run(lbde, "run", scene, "--out", tmp_path / "out", "--quiet")
    assert r.returncode == 0, r.stderr
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["status"] == "ok"


@pytest.mark.parametrize("name,edits,expected", CASES, ids=[c[0] for c in CASES])
def test_bad_scene_is_refused(lbde, tmp_path, name, edits, expected):
    scene = tmp_path / f"{name}.toml"
    scene.write_text(scene_text(edits))
    out = tmp_path / "out"
    r = run(lbde, "run", scene, "--out", out)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    assert len(lines) == 1, r.stderr
    assert str(scene) in lines[0], lines[0]
    assert expected in lines[0], lines[0]
    assert not (out / "summary.json").exists()


def test_stale_summary_is_not_left_claiming_success(lbde, tmp_path):
    good = tmp_path / "good.toml"
    good.write_text(GOOD)
    out = tmp_path / "out"
    assert run(lbde, "run", good, "--out", out, "--quiet").returncode == 0
    bad = tmp_path / "bad.toml"
    bad.write_text(scene_text([("lambda = 0.9", "lambda = 0.4")]))
    assert run(lbde, "run", bad, "--out", out).returncode == 2
    assert json.loads((out / "summary.json").read_text())["status"] == "error"


@pytest.mark.parametrize("assignment,expected", [
    ("collision.lambda=0.2", "key 'collision.lambda': must be > 1/2"),
    ("fluid.nu=oops", "key 'fluid.nu': expected a number, got a string"),
    ("nonsense", "expected key=value"),
    ("fluid.nu.deeper=1", "'nu' is not a table"),
])
def test_bad_override_is_refused(lbde, tmp_path, assignment, expected):
    scene = tmp_path / "good.toml"
    scene.write_text(GOOD)
    r = run(lbde, "run", scene, "--out", tmp_path / "o", "--set", assignment)
    assert r.returncode == 2
    assert expected in r.stderr, r.stderr


def test_missing_scene_file(lbde, tmp_path):
    r = run(lbde, "run", tmp_path / "nope.toml", "--out", tmp_path / "o")
    assert r.returncode == 2
    assert "nope.toml" in r.stderr


def test_bad_usage(lbde):
    r = run(lbde, "frobnicate")
    assert r.returncode == 2
    assert "unknown command" in r.stderr
