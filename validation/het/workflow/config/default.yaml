# HET campaign, default mode (ci/report): the ensemble on which the paper's findings are judged.
# Every cohesion of a seed runs on the same packing (paired samples). The default configuration of
# each run is validation/het/scene.toml (its "choice" comments give the reasons).
mode: default
geometry: {l: 0.03, H: 0.01}            # m: the paper's l; H = l/3 (scene.toml)
# A fixed design (issue 26): 6 seeds, so that the exact one-sided sign test over the seeds can reach
# p = 1/64 = 0.016 (4 seeds: 0.0625, never below 0.05) and the Clopper-Pearson lower bound of a share
# 6/6 = 0.61 > 0.5; no looking and adding.
seeds: [2011, 2012, 2013, 2014, 2015, 2016]
cohesions: [0.25, 1.01, 2.53]           # C/d, N/m (paper 2.4)
dP: 0.2                                 # Pa (paper section 3)
T: 80.0                                 # s simulated per run, long enough for the highest cohesion to decide (a):
                                        # at 40 s two of four samples at 2.53 N/m sat at Me/M0 = 0.45-0.62 still
                                        # eroding, at 60 s seed 2011 at 0.899, still eroding (censored)
fields_seeds: 1                         # fields CSV (Fig. 4) for the first seed only
checkpoint_minutes: 2.0                 # a killed run continues from its last checkpoint
ms_per_step: 4.0                        # cost estimate of one LB step (ETA before the first run ends; Slurm time)
bootstrap: {resamples: 4000, seed: 20110, level: 0.95}
variants:
  base: []
# The studies of the choices the paper leaves open, the grid convergence and the regime map are in
# full.yaml (ci/report --full): even one study in a reduced form does not fit this mode's 12-minute
# budget on two cores when the machine is slow.
studies: {}
