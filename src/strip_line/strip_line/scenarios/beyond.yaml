# Beyond the paper (issue 15, docs/tuning.md): the paper's tuning, the broadband tuning
# and broadband + roll-tone rejection against control off, at 600 and 1300 kgf, with a
# broadband force at the actuators (actuator_noise: 0.1 N RMS, 0.2-50 Hz, the same at all
# five) and the 1 N roll tone at 5 Hz (line speed 2 m/s on the 0.127 m roll), and a speed
# ramp 2 -> 2.4 m/s in 2 s (the tone sliding 5 -> 6 Hz) with the tone rejection on.
# In lockstep:  strip-line run --lockstep --scenario <this file>, then
# strip-bag analyze <bag> (the reduction per phase in % and dB), or
# bench/bench_beyond_line.py, which runs it and also separates the tone from the rest.
name: beyond
duration_s: 124.0
initial_tension_kgf: 600
initial_line_speed_m_s: 2.0
parameters:
  strip_sim:
    eccentricity: {enabled: true, amplitude_n: 1.0}
    actuator_noise: {enabled: true, rms_n: 0.1}
  strip_ppf_controller:
    k_int: 0.0
    tone: {rate_per_s: 1.0}
  gain_scheduler:
    margin: 0.01             # control off: 1 % of the limit (the scheduler owns k_ppf)
    tuning: paper
    tone_rejection: false
    rise_hold_s: 0.5
    rise_rate_n_per_m_s: 100000.0
events:
  - {at_s: 0.0, log: 'control off, 600 kgf'}
  - {at_s: 14.0, set: {scheduler: {margin: 0.8}, controllers: {k_int: 5000.0}},
     log: "paper's tuning, 600 kgf"}
  - {at_s: 28.0, set: {scheduler: {tuning: broadband}}, log: 'broadband tuning, 600 kgf'}
  - {at_s: 42.0, set: {scheduler: {tone_rejection: true}},
     log: 'broadband + tone rejection, 600 kgf'}
  - {at_s: 58.0, line_speed_m_s: 2.4, speed_ramp_s: 2.0,
     log: 'speed ramp 2 -> 2.4 m/s (tone 5 -> 6 Hz), broadband + tone rejection, 600 kgf'}
  - {at_s: 64.0, tension_kgf: 1300, ramp_s: 2.0, line_speed_m_s: 2.0,
     set: {scheduler: {margin: 0.01, tuning: paper, tone_rejection: false},
           controllers: {k_int: 0.0}},
     log: 'control off, 1300 kgf'}
  - {at_s: 80.0, set: {scheduler: {margin: 0.8}, controllers: {k_int: 5000.0}},
     log: "paper's tuning, 1300 kgf"}
  - {at_s: 94.0, set: {scheduler: {tuning: broadband}}, log: 'broadband tuning, 1300 kgf'}
  - {at_s: 108.0, set: {scheduler: {tone_rejection: true}},
     log: 'broadband + tone rejection, 1300 kgf'}
