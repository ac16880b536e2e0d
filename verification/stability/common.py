"""What the three stability studies share: the scenes, the lattice speed of sound, the operators,
a run whose exit status is itself the result."""
from __future__ import annotations

import functools
import math
from pathlib import Path

from harness import runner

HERE = Path(__file__).resolve().parent
SHEAR = HERE / "shear_wave.toml"
DISK = HERE.parent / "disk_drag" / "disk_drag.toml"
ZH = HERE / "zh_channel.toml"
BOX = HERE / "disk_box.toml"
PAIR = HERE / "disk_pair.toml"
POIS = HERE.parent / "poiseuille" / "poiseuille.toml"
CS = 1.0 / math.sqrt(3.0)
OPS = (("bgk", "BGK"), ("trt", "TRT, Lambda = 3/16"), ("trt_het", "TRT, Lambda = 0.36 (the HET's)"))
# The scene keys of each operator of the maps. trt_het: the HET's TRT, whose Lambda = (1.1 - 1/2)^2 stays
# while run.max_mach lowers the step and lambda+ with it (lambda- = 1/2 + Lambda / (lambda+ - 1/2) grows).
OP_SETS = {"bgk": {"collision.model": "bgk"},
           "trt": {"collision.model": "trt", "collision.magic": 3.0 / 16.0},
           "trt_het": {"collision.model": "trt", "collision.magic": 0.36}}

# single-threaded; a run may take long (the maps' unstable cells, the divergence-cost scenes)
run_raw = functools.partial(runner.run_raw, threads=1, timeout_s=900.0)


def fields(raw):
    lat = raw.summary["lattice"]
    return runner.Fields.from_csv(raw.out / "fields_final.csv", int(lat["nx"]), int(lat["ny"]))
