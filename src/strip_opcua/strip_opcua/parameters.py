"""The OPC UA server node's parameters as data (no rclpy): all read-only, declared by
strip_opcua.node at start; the table of docs/opcua.md lists the same."""

# name: (default, description)
PARAMETERS = {
    'host': ('127.0.0.1', 'address to bind (127.0.0.1: this machine only)'),
    'port': (4840, 'TCP port (4840 is the OPC UA default)'),
    'security_policies': (['Basic256Sha256_SignAndEncrypt'],
                          'endpoint security: Basic256Sha256_SignAndEncrypt, '
                          'Basic256Sha256_Sign, Aes256Sha256RsaPss_SignAndEncrypt, None'),
    'allow_anonymous': (False, 'accept anonymous sessions (as viewers)'),
    'pki_dir': ('opcua/pki', 'own certificate (own/), trusted/ and rejected/ client '
                'certificates'),
    'users_file': ('opcua/users.yaml', 'logins and roles (strip-opcua-user)'),
    'stale_after_s': (1.0, 'values turn Bad_NoCommunication when their ROS source is older '
                      'than this [s] (wall clock)'),
    'refresh_period_s': (0.1, 'address space refresh period [s]'),
    'tension_source': ('scenario', 'scenario: SetStripData is refused (the scenario or the '
                       'tension meter publishes /strip/tension); opcua: SetStripData publishes '
                       'it'),
    'tension_min_n': (3922.66, "lowest tension SetStripData accepts [N] (the scheduler's)"),
    'tension_max_n': (14709.98, "highest tension SetStripData accepts [N] (the scheduler's)"),
    'controller_nodes': (['/strip_ppf_controller'], 'controller node names (their command '
                         'services)'),
    'plant_node': ('/strip_sim', 'plant node name (reset service)'),
    'scheduler_node': ('/gain_scheduler', 'gain scheduler node name ("" = none)'),
    'status_node': ('/strip_status', 'line status node name (acknowledge service)'),
    'recorder_node': ('/strip_bag_recorder', 'recorder node name (named recording services; '
                      '"" = none)'),
    'service_timeout_s': (5.0, 'wall time to wait for a command service [s]'),
}
