import importlib.util
from pathlib import Path

VERIFICATION = Path(__file__).resolve().parents[2]


def load_run_all():
    spec = importlib.util.spec_from_file_location("run_all", VERIFICATION / "run_all.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_discover_finds_the_fluid_cases_and_not_the_harness():
    names = {p.parent.relative_to(VERIFICATION).as_posix() for p in load_run_all().discover()}
    assert {"poiseuille", "couette", "zouhe_channel"} <= names
    assert not any(n.startswith("harness") for n in names)


def test_longest_cases_start_first(tmp_path):
    """Known durations order the cases (longest first); untimed cases flagged `long` in cases.txt lead the rest."""
    m = load_run_all()
    cases = {p.parent.relative_to(VERIFICATION).as_posix(): p for p in m.discover()}
    known = {"full": {"poiseuille": 5.0, "couette": 50.0}}
    assert m.expected_seconds(cases["couette"], "full", known) > m.expected_seconds(cases["poiseuille"], "full", known)
    assert m.expected_seconds(cases["disk_torque"], "full", {}) > m.expected_seconds(cases["couette"], "full", known)
    assert m.expected_seconds(cases["poiseuille"], "gate", known) == 0.0


def test_the_case_list_names_every_case_folder_once():
    """cases.txt (read by ctest and run_all.py) lists every folder holding a case.py, each once."""
    m = load_run_all()
    listed = list(m.case_flags())
    folders = {p.parent.name for p in VERIFICATION.glob("*/case.py")} - {"harness"}  # harness/case.py: the Case class
    assert len(listed) == len(set(listed)) and set(listed) == folders
    assert m.runs_alone(VERIFICATION / "performance" / "case.py")
