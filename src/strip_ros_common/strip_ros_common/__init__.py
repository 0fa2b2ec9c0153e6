"""Shared ROS plumbing of the strip stabilizer graph (topics, QoS, conversions)."""
