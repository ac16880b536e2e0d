"""Progress of a long `lbde run` when stderr is not a terminal: a line every ~10 s (step, simulated time,
steps/s, ETA) in the main phase and in the output.mean_last phase; --quiet silences it. Three runs too
long to finish, side by side, stopped by SIGINT after 12.5 s (more than one interval)."""
import re
import signal
import subprocess
import time

SCENE = """# tests/test_progress.py: a periodic box at rest, run far longer than the test waits
[domain]
lx = 1.6e-3
ly = 1.6e-3
h = 1.0e-4
[fluid]
nu = 1.0e-6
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
[run]
steps = 1000000000
[output]
vtk = false
fields_csv = false
monitor_every = 100000
"""

LINE = re.compile(r"^lbde: (output\.mean_last: )?step (\d+) / (\d+)  t = \S+ s  [\d.]+ steps/s  ETA \d+ s$")


def progress_lines(err):
    return [m for m in (LINE.match(l) for l in err.splitlines()) if m]


def test_progress_lines_when_stderr_is_not_a_terminal(lbde, tmp_path):
    scene = tmp_path / "box.toml"
    scene.write_text(SCENE)
    runs = {
        "main": [],
        "mean": ["--set", "run.steps=10", "--set", "output.mean_last=1000000000"],
        "quiet": ["--quiet"],
    }
    procs = {k: subprocess.Popen([lbde, "run", str(scene), "--out", str(tmp_path / k), "--threads", "1", *a],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for k, a in runs.items()}
    time.sleep(12.5)
    out = {}
    for k, p in procs.items():
        p.send_signal(signal.SIGINT)
        out[k] = p.communicate(timeout=60)
        assert p.returncode == 4, f"{k}: the run should end interrupted (4), got {p.returncode}: {out[k][1]}"
    main, mean, quiet = (out[k][1] for k in ("main", "mean", "quiet"))
    assert "\r" not in main + mean, "a terminal's \\r line in a log"
    m = progress_lines(main)
    assert m and not m[0].group(1), f"no progress line in the main phase:\n{main}"
    assert int(m[0].group(3)) == 1000000000 and int(m[0].group(2)) > 0
    mm = [x for x in progress_lines(mean) if x.group(1)]
    assert mm, f"no progress line in the output.mean_last phase:\n{mean}"
    assert int(mm[0].group(3)) == 1000000000
    assert not progress_lines(quiet) and "steps/s" not in quiet, f"--quiet printed progress:\n{quiet}"
