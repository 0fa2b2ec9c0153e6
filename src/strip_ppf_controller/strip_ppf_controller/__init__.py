"""PPF + flatness controller node: one channel per actuator pair (see docs/controller.md)."""
