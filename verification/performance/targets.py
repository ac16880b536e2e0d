"""Targets of the performance issue: measured and reported, never asserted; the D2Q9 byte count."""

BYTES_PER_UPDATE_MIN = 144.0  # 9 reads + 9 writes of 8 B per node (D2Q9, double)

# Targets of the issue: measured and reported, never asserted.
TARGET_ROOFLINE = 0.70      # periodic BGK/TRT MLUPS >= 70 % of B_nt / 144 B
TARGET_SCENE = 0.85         # channel and drag MLUPS >= 85 % of the periodic kernel's
TARGET_HET_LATTICE = 0.70   # HET-like lattice part >= 70 % of the periodic kernel's MLUPS
TARGET_DEM_1 = 1.5e7        # disk-steps/s, 1e4 bonded disks, one core
TARGET_DEM_2 = 3.0e7        # disk-steps/s, 1e4 bonded disks, two cores
TARGET_DEM_SPREAD = 0.25    # cost per disk-step from 1e3 to 1e5 disks within 25 %
# Through `lbde run`, one thread, same-run ratios (user_runs.py; issue "every run as fast as the
# benchmark says"): the YADE-sized scene's MLUPS against its periodic lattice; the real HET scene's
# lattice part against its periodic lattice, its DE part, its whole step; two threads; neighbours.
TARGET_USER_YADE = 0.70
TARGET_USER_HET_LATTICE = 0.80
TARGET_USER_HET_DEM = 3.0e7    # disk-steps/s
TARGET_USER_HET_STEP_MS = 1.0  # ms per LB step, one thread
TARGET_USER_SPEEDUP = 1.6      # two threads against one, each scene
TARGET_USER_SIDE = 0.90        # two --threads 1 runs side by side: each keeps 90 % of one alone
TARGET_USER_BUSY = 1.0         # a 2-thread run beside a process holding a core: not slower than 1 thread
