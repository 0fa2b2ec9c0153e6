"""Shared ROS plumbing of the strip stabilizer graph (topic names, QoS profiles, parameter
descriptors, the node entry point)."""
