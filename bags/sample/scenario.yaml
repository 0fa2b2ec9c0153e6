# The committed sample recording (bags/sample): a short version of the default scenario,
# recorded by `strip-line run --scenario bags/sample/scenario.yaml` (lockstep clock,
# default line configuration).
name: sample
duration_s: 20.0
initial_tension_kgf: 600
events:
  - {at_s: 0.0, set: {scheduler: {margin: 0.01}, controllers: {k_int: 0.0}},
     log: 'control off at 600 kgf'}
  - {at_s: 4.0, set: {scheduler: {margin: 0.8}, controllers: {k_int: 5000.0}},
     log: 'PPF + flatness control on'}
  - {at_s: 9.0, set: {plant: {crossbow.enabled: true, crossbow.depth_m: 0.001}},
     log: 'crossbow 1 mm appears; the integral loop flattens the strip'}
  - {at_s: 13.0, tension_kgf: 1300, log: 'tension step to 1300 kgf'}
