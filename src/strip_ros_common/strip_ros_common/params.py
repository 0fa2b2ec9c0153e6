"""Parameter descriptors of the graph's nodes, built from (default, text, range, read-only).

Every node lists its parameters as data; this turns one entry into the
ParameterDescriptor that ``declare_parameter`` takes, with the range that the standard
SetParameters service enforces before the node's own on-set validation runs.
"""

from __future__ import annotations

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
)

_ARRAY_TYPES = ((bool, ParameterType.PARAMETER_BOOL_ARRAY),
                (int, ParameterType.PARAMETER_INTEGER_ARRAY),
                (float, ParameterType.PARAMETER_DOUBLE_ARRAY),
                (str, ParameterType.PARAMETER_STRING_ARRAY))


def descriptor(name: str, default, description: str, bounds=None,
               read_only: bool = False) -> ParameterDescriptor:
    """Descriptor of one parameter; ``bounds`` (low, high) applies to numeric scalars."""
    d = ParameterDescriptor(name=name, description=description, read_only=read_only)
    if isinstance(default, bool):
        d.type = ParameterType.PARAMETER_BOOL
    elif isinstance(default, int):
        d.type = ParameterType.PARAMETER_INTEGER
        if bounds is not None:
            d.integer_range = [IntegerRange(from_value=int(bounds[0]), to_value=int(bounds[1]),
                                            step=1)]
    elif isinstance(default, float):
        d.type = ParameterType.PARAMETER_DOUBLE
        if bounds is not None:
            d.floating_point_range = [FloatingPointRange(
                from_value=float(bounds[0]), to_value=float(bounds[1]), step=0.0)]
    elif isinstance(default, str):
        d.type = ParameterType.PARAMETER_STRING
    elif isinstance(default, (list, tuple)) and default:
        d.type = next(t for kind, t in _ARRAY_TYPES if isinstance(default[0], kind))
    return d
