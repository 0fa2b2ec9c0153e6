# strip-line default configuration (docs/line.md).  A --config file is merged over
# this one key by key, so it only needs what it changes.
line:
  clock: lockstep          # lockstep (simulated time, deterministic) | realtime
  controllers: single      # single: five channels in one process | per_channel
  channels: [1, 2, 3, 4, 5]
  scheduler: true          # start the gain scheduler (if installed)
  status: true             # start strip_status: /strip/line_status, /diagnostics_agg
  opcua: true              # start strip_opcua, the OPC UA server (docs/opcua.md); its exit
                           # is reported, the line goes on
  tension_source: scenario # scenario | opcua: who publishes /strip/tension (opcua: the
                           # line PLC through SetStripData)
  record: true             # start `strip-bag record` into bag_dir/<timestamp>/
  bag_dir: bags
  log_dir: log             # node logs and the generated parameter file
  status_period_s: 1.0     # live status line period (wall clock)
  startup_timeout_s: 60.0  # the recorder must be up within this
  stop_timeout_s: 5.0      # SIGINT, wait, SIGTERM, wait, SIGKILL
  on_node_exit:            # per process class (docs/line.md, Supervision)
    critical: stop         # plant, controllers, scheduler, scenario: stop | continue
                           # (continue: the others run on, exit 1 at the end)
    non_critical: restart  # recorder, bridges: restart (with back-off) | continue | stop
  restart_delay_s: 0.5     # first restart of a lost non-critical process; doubles for
  restart_delay_max_s: 30.0  # each loss in a row up to this (reset after 60 s running)
  ros_domain_id: 42        # DDS domain unless ROS_DOMAIN_ID is set (docs/deploy.md);
                           # not 0, the default every other ROS installation uses
  discovery_range: localhost  # unless ROS_AUTOMATIC_DISCOVERY_RANGE is set: off |
                           # localhost | subnet | system_default.  Across hosts keep
                           # localhost and name the other hosts in static_peers
  static_peers: []         # unless ROS_STATIC_PEERS is set: addresses of the other hosts
  recording:               # what the recorder keeps (docs/recording.md, Long recordings)
    continuous: true       # every message into bag_dir/<timestamp>/
    split_duration_s: 3600 # a new split file past this much recorded time (0: never):
                           # each split's index is released when it closes
    split_size_mb: 0       # ... or past this size (0: never)
    keep_gb: 0             # retention: delete the oldest whole splits beyond this (0: all)
    keep_hours: 0          # ... or older than this span of recording (0: all)
    snapshot: false        # ring buffer: a bag of the time around every fault
    snapshot_before_s: 60.0
    snapshot_after_s: 60.0
    min_free_mb: 64        # stop writing cleanly (and raise an alarm) below this free space
  fifo_priority: 50        # real time only: plant and controllers under SCHED_FIFO N
                           # where permitted (else normal scheduling and a warning);
                           # 0 = never.  Lockstep does not use it.  See
                           # bench/bench_graph.py and bench/bench_clock_modes.py
  foxglove: true           # Foxglove WebSocket server `strip-bag live` (docs/live.md)
  foxglove_host: 127.0.0.1 # another address also needs foxglove_allow_remote: true
  foxglove_port: 8765
  foxglove_allow_remote: false
  foxglove_max_rate_hz: 0.0  # per topic to the clients; 0 = every message (1 kHz)
  foxglove_parameters: false # clients may set parameters and call services
  foxglove_tls_cert: ''    # PEM certificate and PKCS#8 key: wss:// only
  foxglove_tls_key: ''

parameters:
  strip_sim:               # docs/plant.md
    sample_period_s: 0.001
    actuator_model: ideal
    eccentricity:
      enabled: true
      amplitude_n: 1.0
      frequency_hz: 5.0
    lockstep:
      startup_timeout_s: 30.0
      channel_timeout_s: 1.0
  strip_ppf_controller:    # docs/controller.md
    filter_frequency_hz: 5.0
    # The paper's K_int = 10 N/(m s) would take ~1000 s to flatten the strip with this
    # model (time constant 1 / (K_int lambda(g)), lambda(g) = 6e-5..4e-4 m/N at 600 kgf);
    # 5000 removes 95 % of a crossbow in about 6 s and keeps the loop stable.
    k_int: 5000.0
  gain_scheduler:          # docs/scheduler.md
    # The broadband tuning (the node's default) beats the paper's only where the roll
    # tone is rejected too, which needs the line speed in the running line (not yet
    # published by the plant and scenario nodes). Without it the tuned ~10 Hz filter
    # lets the 5 Hz eccentricity through: default scenario at 1300 kgf, control on
    # against control off, +2.1 dB broadband against -3.3 dB paper (strip-line simulate).
    tuning: paper
    margin: 0.8
    tension_min_n: 3922.66   # 400 kgf: the plant's modelled range
    tension_max_n: 14709.98  # 1500 kgf
  strip_scenario:
    tension_period_s: 0.01
  strip_opcua:             # docs/opcua.md
    host: 127.0.0.1
    port: 4840
    security_policies: [Basic256Sha256_SignAndEncrypt]
    allow_anonymous: false
    pki_dir: opcua/pki
    users_file: opcua/users.yaml
