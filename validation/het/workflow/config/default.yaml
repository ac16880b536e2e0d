# HET campaign, default mode (ci/report): the ensemble on which the paper's findings are judged.
# Every cohesion of a seed runs on the same packing (paired samples). The default configuration of
# each run is validation/het/scene.toml (its "choice" comments give the reasons).
mode: default
geometry: {l: 0.03, H: 0.01}            # m: the paper's l; H = l/3 (scene.toml)
seeds: [2011, 2012, 2013, 2014]
cohesions: [0.25, 1.01, 2.53]           # C/d, N/m (paper 2.4)
dP: 0.2                                 # Pa (paper section 3)
T: 40.0                                 # s simulated per run
fields_seeds: 1                         # fields CSV (Fig. 4) for the first seed only
checkpoint_minutes: 2.0                 # a killed run continues from its last checkpoint
ms_per_step: 4.0                        # cost estimate of one LB step (ETA before the first run ends; Slurm time)
bootstrap: {resamples: 4000, seed: 20110, level: 0.95}
variants:
  base: []
  damping0.2: ["dem.local_damping=0.2"]         # Cundall damping 0.2 also during the flow (YADE's default)
# One study in a reduced form (the choice the verdict hinges on most): the damping in the flow on the
# first two seeds at the lowest and highest cohesion, paired with the main runs (four runs more). The
# other studies, the grid convergence and the regime map are in full.yaml (beyond the 12-minute
# budget on two cores).
studies:
  damping:
    choice: "Cundall local damping in the flow (dem.local_damping); reduced: seeds 2011, 2012 at C/d = 0.25 and 2.53 N/m"
    seeds: [2011, 2012]
    cohesions: [0.25, 2.53]
    levels:
      - {label: "0 (default: the authors' practice, damped settling, undamped flow)", variant: base}
      - {label: "0.2 (YADE's default, also in the flow)", variant: damping0.2}
