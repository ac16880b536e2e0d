# HET campaign, full mode (ci/report --full): ten seeds, the studies of the choices the paper leaves
# open (one at a time), grid convergence (d/10 and d/14) and the regime map over dP x cohesion.
mode: full
geometry: {l: 0.03, H: 0.01}
# a fixed design of 20 seeds (issue 26): the sign test decides with 15 of 20 seeds agreeing (p = 0.021)
seeds: [2011, 2012, 2013, 2014, 2015, 2016, 2017, 2018, 2019, 2020,
        2021, 2022, 2023, 2024, 2025, 2026, 2027, 2028, 2029, 2030]
cohesions: [0.25, 1.01, 2.53]
dP: 0.2
T: 80.0
fields_seeds: 1
checkpoint_minutes: 5.0
ms_per_step: 4.0
bootstrap: {resamples: 4000, seed: 20110, level: 0.95}
variants:
  base: []                                      # scene.toml as it stands
  damping0.2: ["dem.local_damping=0.2"]         # Cundall damping 0.2 also during the flow (YADE's default)
  rf0.6: ["coupling.radius_factor=0.6"]
  rf0.8: ["coupling.radius_factor=0.8"]
  rf1.0: ["coupling.radius_factor=1.0"]
  nowallbonds: ["dem.bond_walls=false"]
  gap_paper: ["dem.bond_gap=\"paper\""]
  safety0.4: ["dem.safety=0.4"]
  h14: ["domain.h=3.5714285714285716e-05"]      # l/840: d_mean/h = 14.2 (base: l/600, d_mean/h = 10.1);
                                                # the same Mach bound as base: the grid study isolates h
  mach0.05: ["run.max_mach=0.05"]               # half the paper's bound: compressibility error ~ M^2, a quarter
  nobound: ["run.max_mach=0"]                   # the fixed step (TRT Lambda = 0.36 at lambda = 1.1 = the paper's BGK)
# The studies run on the first six seeds (the default mode's: the sign test can decide at n = 6) at the
# lowest and highest cohesion over 80 s (the default mode's T; their default level shares those seeds'
# runs of the regime map at the paper's dP): 12 paired runs per level.
studies:
  damping:
    choice: "Cundall local damping in the flow (dem.local_damping)"
    seeds: [2011, 2012, 2013, 2014, 2015, 2016]
    cohesions: [0.25, 2.53]
    T: 80.0
    levels:
      - {label: "0 (default: the authors' practice, damped settling, undamped flow)", variant: base}
      - {label: "0.2 (YADE's default, also in the flow)", variant: damping0.2}
  radius_factor:
    choice: "hydrodynamic radius factor (coupling.radius_factor)"
    seeds: [2011, 2012, 2013, 2014, 2015, 2016]
    cohesions: [0.25, 2.53]
    T: 80.0
    levels:
      - {label: "0.6", variant: rf0.6}
      - {label: "0.7 (default)", variant: base}
      - {label: "0.8", variant: rf0.8}
      - {label: "1.0", variant: rf1.0}
  wall_bonds:
    choice: "bonds between the sample and the walls (dem.bond_walls)"
    seeds: [2011, 2012, 2013, 2014, 2015, 2016]
    cohesions: [0.25, 2.53]
    T: 80.0
    levels:
      - {label: "bonded to the walls (default)", variant: base}
      - {label: "no wall bonds", variant: nowallbonds}
  bond_gap:
    choice: "bond gap rule (dem.bond_gap)"
    seeds: [2011, 2012, 2013, 2014, 2015, 2016]
    cohesions: [0.25, 2.53]
    T: 80.0
    levels:
      - {label: "stress_free (default)", variant: base}
      - {label: "paper", variant: gap_paper}
  de_safety:
    choice: "DE step safety factor (dem.safety)"
    seeds: [2011, 2012, 2013, 2014, 2015, 2016]
    cohesions: [0.25, 2.53]
    T: 80.0
    levels:
      - {label: "0.8 (default)", variant: base}
      - {label: "0.4", variant: safety0.4}
  mach_bound:
    choice: "the Mach bound of the adaptive LB step (run.max_mach; paper: M = u/C <= 0.1)"
    seeds: [2011, 2012, 2013, 2014, 2015, 2016]
    cohesions: [0.25, 2.53]
    T: 80.0
    levels:
      - {label: "u/C <= 0.05", variant: mach0.05}
      - {label: "u/C <= 0.1 (default, the paper's)", variant: base}
      - {label: "no bound (the fixed step: u/C up to about 0.5)", variant: nobound}
grid:
  seeds: [2011, 2012, 2013, 2014]
  T: 40.0                              # t(Me/M0 = 0.25) observed at every cohesion (at 20 s 2.53 N/m is censored)
  levels:
    - {label: "h = l/600 (d/10, default)", variant: base, d_over_h: 10.1}
    - {label: "h = l/840 (d/14)", variant: h14, d_over_h: 14.2}
regime:
  seeds: [2011, 2012, 2013, 2014, 2015, 2016]
  T: 80.0
  dP: [0.1, 0.2, 0.4, 0.8]
