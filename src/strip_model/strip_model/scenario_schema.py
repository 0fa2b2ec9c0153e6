"""Parameter schema of the scenario runner node ``strip_scenario`` (strip_line)."""

from __future__ import annotations

from .schema import Param, Schema

SCENARIO_SCHEMA = Schema('strip_scenario', (
    Param('scenario_file', '', 'scenario YAML file (required)', read_only=True),
    Param('targets.plant', '/strip_sim', 'plant node name', read_only=True),
    Param('targets.controllers', ['/strip_ppf_controller'], 'controller node names',
          read_only=True),
    Param('targets.scheduler', '/gain_scheduler', "scheduler node name ('' = none)",
          read_only=True),
    Param('tension_period_s', 0.01, 'tension publishing period (simulated time)', unit='s',
          low=1e-4, high=10.0, read_only=True),
    Param('service_timeout_s', 10.0, 'wall time to wait for a target node', unit='s',
          low=0.1, high=600.0, read_only=True),
    Param('fail_on_rejected', False, 'exit with code 3 if a node rejected a change',
          read_only=True),
    Param('publish_tension', True, "publish the scenario's tension (false when the line PLC "
          'sets it through the OPC UA server: line.tension_source opcua)', read_only=True),
))
"""The scenario runner's parameters."""
