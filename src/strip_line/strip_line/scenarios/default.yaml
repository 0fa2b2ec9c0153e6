# Default demo scenario (about 66 s simulated): PPF damping of the 5 Hz roller
# eccentricity at 600 kgf, the flatness loop removing a 1 mm crossbow, the air knife
# (once the crossbow is mostly flat), tension ramp 600 -> 800 kgf and step to 1300 kgf
# (the scheduler raises K_PPF once its tension cross-check has seen the new tension in
# the strip's resonance), control off and on again, the way back down to 600 kgf (the
# gain falls first), and a false tension reading (the meter says 1300 kgf while the
# strip stays at 600 kgf: the cross-check holds the gain and reports it).
name: default
duration_s: 66.0
initial_tension_kgf: 600
events:
  - {at_s: 0.0, log: '600 kgf, 5 Hz eccentricity 1 N, PPF + flatness control on'}
  - {at_s: 8.0, set: {plant: {crossbow.enabled: true, crossbow.depth_m: 0.001}},
     log: 'crossbow 1 mm appears; the integral loop flattens the strip'}
  # the air knife: the broadband excitation in which the scheduler's tension cross-check
  # sees the strip's first resonance (without it a rise waits); on after the crossbow is
  # mostly flattened (the crossbow appearing under it would look like a drift to the
  # instability guard)
  - {at_s: 12.0, set: {plant: {air_knife.enabled: true, air_knife.rms_n: 0.5}},
     log: 'air-knife noise on'}
  - {at_s: 16.0, tension_kgf: 800, ramp_s: 2.0, log: 'tension ramp to 800 kgf'}
  - {at_s: 24.0, tension_kgf: 1300, log: 'tension step to 1300 kgf'}
  # vibration control off and on as an operator does it (the controllers' command
  # service, bumpless; the scheduler keeps scheduling K_PPF meanwhile, and the flatness
  # loop keeps the strip flat)
  - {at_s: 36.0, command: {controllers: {set_vibration_control: false}},
     log: 'control off'}
  - {at_s: 42.0, command: {controllers: {set_vibration_control: true}},
     log: 'control on'}
  - {at_s: 48.0, tension_kgf: 600, ramp_s: 4.0, log: 'tension back to 600 kgf'}
  - {at_s: 54.0, tension_reading_kgf: 1300,
     log: 'the tension meter reads 1300 kgf while the strip stays at 600 kgf'}
  - {at_s: 64.0, tension_reading_kgf: null, log: 'the meter reads right again'}
