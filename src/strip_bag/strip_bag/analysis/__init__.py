"""`strip-bag analyze`: vibration, spectra, flatness, gains and faults of a session (no rclpy).

Modules: signals (what is measured), phases (where the session changes), plots,
report (tables and files); strip_bag.analyze runs them.

Signals (all on the sample-time axis of the gap stamps, see series.time_map):
* displacement w_i(t) [m] per channel from /strip/displacement_true (the plant's truth),
  else nominal_gap - gap from /strip/gaps;
* vibration = w minus its mean over the sliding window; RMS and peak |.| per window
  [m] (window `window_s`, evaluated every window/10);
* flatness error = largest distance of the window-mean displacements from their best
  straight line across the width (a straight line is flat, paper section 3.4) [m];
* force commands, tension, K_PPF (parameter events / params file / schedule), K_crit
  (plant status / schedule), faults and contact events (status level >= WARN).

Phases: change points of the recorded data: control on/off (force commands above 1 mN
in more than half a window, and K_PPF at least 5 % of K_crit), K_PPF changes (> 1 %),
tension steps (> 2 %), the first contact fault.  Change points closer than 2 s form one
transition (a ramp); the phase's statistics and spectra start after it plus 1 s (one
window if longer, at most 30 % of the phase).  A phase of which no whole window was
recorded (a gap in the recording: a restarted recorder) is named "not recorded" and has
no statistics.  The recorded scenario (the strip-line
format, read by strip_model.scenario, the parser strip-line runs) names the phases; with
simulated-time stamps (lockstep) its events also start phases.  Vibration reduction of a
controlled phase = 1 - RMS / RMS of the open-loop phase at the same tension (the latest
earlier one, else a later one; none at another tension), also in dB: 20 log10(RMS / RMS
of that phase).
"""
