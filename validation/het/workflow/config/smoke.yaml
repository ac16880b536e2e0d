# HET campaign, smoke mode (ctest validation.het.smoke): the whole workflow on a 6 mm x 2 mm box
# for 20 LB steps, two seeds, a study, a grid level and a dP sweep, so that every rule runs.
# The inlet guard sink is widened over the first quarter of the sample: those disks must go.
mode: smoke
geometry: {l: 0.006, H: 0.002}
seeds: [2011, 2012]
cohesions: [0.25, 2.53]
dP: 0.2
T: 0.01
fields_seeds: 1
checkpoint_minutes: 0.0
ms_per_step: 0.5
bootstrap: {resamples: 200, seed: 20110, level: 0.95}
extra_sets: ["output.monitor_every=1", "output.particle_series_every=10", "output.fields_csv_every=10",
             "sinks.1.max=[0.002, 0.002]"]
variants:
  base: []
  damping0.2: ["dem.local_damping=0.2"]
  h14: ["domain.h=3.5714285714285716e-05"]
  h20: ["domain.h=2.5e-05"]
studies:
  damping:
    choice: "Cundall local damping in the flow (dem.local_damping)"
    seeds: [2011, 2012]
    cohesions: [0.25]
    levels:
      - {label: "0 (default)", variant: base}
      - {label: "0.2", variant: damping0.2}
grid:
  seeds: [2011]
  cohesions: [0.25]
  levels:
    - {label: "h = l/120 (default)", variant: base, d_over_h: 10.1}
    - {label: "h = l/168", variant: h14, d_over_h: 14.2}
    - {label: "h = l/240, half the time", variant: h20, d_over_h: 20.2, T: 0.005}
regime:
  seeds: [2011]
  cohesions: [0.25]
  dP: [0.2, 0.4]
