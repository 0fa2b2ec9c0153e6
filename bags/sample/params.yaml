/strip_sim:
  ros__parameters:
    sample_period_s: 0.001
    actuator_model: ideal
    eccentricity: {enabled: true, amplitude_n: 1.0, frequency_hz: 5.0}
    lockstep:
      startup_timeout_s: 30.0
      channel_timeout_s: 1.0
      channels: [1, 2, 3, 4, 5]
    mode: lockstep
    use_sim_time: false
/strip_ppf_controller:
  ros__parameters:
    filter_frequency_hz: 5.0
    k_int: 5000.0
    use_sim_time: true
    input_timeout_s: 1.0
    channels: [1, 2, 3, 4, 5]
/gain_scheduler:
  ros__parameters:
    margin: 0.8
    tension_min_n: 3922.66
    tension_max_n: 14709.98
    use_sim_time: true
    controller_nodes: [/strip_ppf_controller]
/strip_scenario:
  ros__parameters:
    tension_period_s: 0.01
    use_sim_time: true
    scenario_file: /tmp/unify/sample/scenario.yaml
    targets:
      plant: /strip_sim
      controllers: [/strip_ppf_controller]
      scheduler: /gain_scheduler
