# Default demo scenario (about 60 s simulated): PPF damping of the 5 Hz roller
# eccentricity at 600 kgf, the flatness loop removing a 1 mm crossbow, tension ramp
# 600 -> 800 kgf and step to 1300 kgf (the scheduler raises K_PPF), the air knife,
# control off and on again, and the way back down to 600 kgf (the gain falls first).
name: default
duration_s: 60.0
initial_tension_kgf: 600
events:
  - {at_s: 0.0, log: '600 kgf, 5 Hz eccentricity 1 N, PPF + flatness control on'}
  - {at_s: 8.0, set: {plant: {crossbow.enabled: true, crossbow.depth_m: 0.001}},
     log: 'crossbow 1 mm appears; the integral loop flattens the strip'}
  - {at_s: 16.0, tension_kgf: 800, ramp_s: 2.0, log: 'tension ramp to 800 kgf'}
  - {at_s: 24.0, tension_kgf: 1300, log: 'tension step to 1300 kgf'}
  - {at_s: 30.0, set: {plant: {air_knife.enabled: true, air_knife.rms_n: 0.5}},
     log: 'air-knife noise on'}
  # control off: the scheduler owns k_ppf (it re-sends it every 2 s), so the gain is
  # taken down through its margin (0.01 is its lowest: 1 % of the limit) and the
  # flatness integral through k_int
  - {at_s: 36.0, set: {scheduler: {margin: 0.01}, controllers: {k_int: 0.0}},
     log: 'control off'}
  - {at_s: 42.0, set: {scheduler: {margin: 0.8}, controllers: {k_int: 5000.0}},
     log: 'control on'}
  - {at_s: 48.0, tension_kgf: 600, ramp_s: 4.0, log: 'tension back to 600 kgf'}
