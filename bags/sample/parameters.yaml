/gain_scheduler:
  ros__parameters:
    actuator_model: ideal
    controller_nodes:
    - /strip_ppf_controller
    diagnostics_period_s: 1.0
    guard_enabled: true
    guard_excursion_limit_m: 0.006
    guard_floor_m: 0.0005
    guard_growth_factor: 1.6
    guard_growth_windows: 4
    guard_min_window_growth: 1.1
    guard_smoothing_s: 0.1
    guard_trip_gain_fraction: 0.25
    guard_window_s: 0.2
    magnet_bias_current_a: 0.65
    magnet_negative_stiffness_n_per_m: 0.0
    magnet_nominal_gap_m: 0.015
    magnet_static_force_n: 0.0
    margin: 0.8
    nominal_gap_m: 0.015
    precompute_step_n: 500.0
    resync_period_s: 2.0
    rise_deadband_n: 50.0
    rise_hold_s: 1.0
    rise_rate_n_per_m_s: 500.0
    start_type_description_service: true
    tension_max_n: 14709.98
    tension_min_n: 3922.66
    tension_resolution_n: 10.0
    thickness_m: 0.0008
    update_period_s: 0.1
    use_sim_time: true
    width_m: 1.2
/strip_line_monitor:
  ros__parameters:
    start_type_description_service: true
    use_sim_time: false
/strip_ppf_controller:
  ros__parameters:
    channel: 0
    channels:
    - 1
    - 2
    - 3
    - 4
    - 5
    diagnostics_period_s: 1.0
    filter_damping: 0.7
    filter_frequency_hz: 5.0
    flatness_reference_m:
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    force_limit_n: 180.0
    gain_transfer_time_s: 0.02
    gap_valid_max_m: 0.03
    gap_valid_min_m: 0.0
    input_timeout_s: 1.0
    k_int: 5000.0
    k_ppf: 4111.825856540278
    max_sample_age_s: 0.02
    nominal_gap_m: 0.015
    sample_period_s: 0.001
    start_type_description_service: true
    use_sim_time: true
/strip_scenario:
  ros__parameters:
    fail_on_rejected: false
    scenario_file: /tmp/unify/sample/scenario.yaml
    service_timeout_s: 10.0
    start_type_description_service: true
    targets.controllers:
    - /strip_ppf_controller
    targets.plant: /strip_sim
    targets.scheduler: /gain_scheduler
    tension_period_s: 0.01
    use_sim_time: true
/strip_sim:
  ros__parameters:
    actuator_model: ideal
    air_knife.band_hz:
    - 1.0
    - 30.0
    air_knife.band_y_m:
    - 0.05
    - 0.15
    air_knife.enabled: false
    air_knife.rms_n: 0.5
    bias_current_a: 0.65
    command_timeout_s: 0.05
    contact_gap_m: 0.0005
    crossbow.depth_m: 0.001
    crossbow.enabled: true
    crossbow.reference_tension_n: 5883.99
    crossbow.shape: parabolic
    eccentricity.amplitude_n: 1.0
    eccentricity.enabled: true
    eccentricity.entry_x_m:
    - 0.0
    - 0.1
    - 0.2
    - 0.3
    - 0.4
    - 0.5
    - 0.6
    - 0.7
    - 0.8
    - 0.9
    - 1.0
    - 1.1
    - 1.2
    eccentricity.entry_y_m: 0.2
    eccentricity.frequency_hz: 5.0
    eccentricity.phase_rad: 0.0
    expansion_tensions: 3
    force_limit_n: 180.0
    initial_tension_n: 5883.99
    krylov_q: 16
    lockstep.channel_timeout_s: 1.0
    lockstep.channels:
    - 1
    - 2
    - 3
    - 4
    - 5
    lockstep.resend_period_s: 0.02
    lockstep.startup_timeout_s: 30.0
    mode: lockstep
    nominal_gap_m: 0.015
    publish.clock_every: 5
    publish.truth_every: 1
    realtime.min_loops_closed_pct: 99.0
    sample_period_s: 0.001
    seed: 0
    sensor.fault_channel: 0
    sensor.noise_m: 2.0e-06
    sensor.offset_m:
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    start_type_description_service: true
    status_period_s: 1.0
    strip.thickness_m: 0.0008
    strip.width_m: 1.2
    substeps: 2
    tension_max_n: 14709.974999999999
    tension_min_n: 3922.66
    use_sim_time: false
