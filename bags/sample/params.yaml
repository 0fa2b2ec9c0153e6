strip_sim:
  ros__parameters:
    mode: lockstep
    crossbow.enabled: true
    crossbow.depth_m: 0.001
    air_knife.enabled: true
strip_ppf_controller:
  ros__parameters:
    use_sim_time: true
    k_ppf: 0.0
    k_int: 0.0
