"""Gain scheduler and instability guard node (see docs/scheduler.md)."""
