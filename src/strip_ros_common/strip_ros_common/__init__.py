"""Shared ROS plumbing of the strip stabilizer graph: topic names, QoS profiles, status
keys, node main, parameters declared from the core schemas."""
