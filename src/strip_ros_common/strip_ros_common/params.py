"""ROS side of the parameter schemas (strip_model.schema): descriptors, declare, validate.

Every node lists its parameters as data in the ROS-free core (a ``Schema``);
:func:`declare_schema` declares the whole schema on a node with a ParameterDescriptor per
entry (description with unit, the range that the standard SetParameters service
enforces, read-only), validates the start values, and refuses a bad set at run time with
the schema's reason.  :func:`descriptor` builds one descriptor from loose values.
"""

from __future__ import annotations

from typing import Callable

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
    SetParametersResult,
)
from strip_model.schema import Param, ParameterError, Schema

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


def schema_descriptor(param: Param) -> ParameterDescriptor:
    """The ParameterDescriptor of one schema entry (strip_model.schema.Param).

    The unit goes into the description, the numeric range of a scalar into
    floating_point_range / integer_range (an open end is enforced by the on-set check),
    choices, array length and open ends into additional_constraints.
    """
    text = param.description + (f' [{param.unit}]' if param.unit and param.unit != '-'
                                else '')
    d = ParameterDescriptor(name=param.name, description=text, read_only=param.read_only,
                            type=_SCHEMA_TYPES[param.type])
    rule = param.range_text()
    if rule:
        d.additional_constraints = rule.replace('`', '')
    if not param.is_array and param.low is not None and param.high is not None:
        if param.type == 'int':
            d.integer_range = [IntegerRange(from_value=int(param.low),
                                            to_value=int(param.high), step=1)]
        elif param.type == 'float':
            d.floating_point_range = [FloatingPointRange(
                from_value=float(param.low), to_value=float(param.high), step=0.0)]
    return d


_SCHEMA_TYPES = {'bool': ParameterType.PARAMETER_BOOL, 'int': ParameterType.PARAMETER_INTEGER,
                 'float': ParameterType.PARAMETER_DOUBLE,
                 'str': ParameterType.PARAMETER_STRING,
                 'bool[]': ParameterType.PARAMETER_BOOL_ARRAY,
                 'int[]': ParameterType.PARAMETER_INTEGER_ARRAY,
                 'float[]': ParameterType.PARAMETER_DOUBLE_ARRAY,
                 'str[]': ParameterType.PARAMETER_STRING_ARRAY}


class SchemaParameters:
    """A node's parameters declared from a schema, validated at start and on every set.

    ``values`` holds the current values ({name: value}, arrays as lists).  ``check``
    (optional) is a further rule ``check(values) -> ''`` or the reason, for what needs
    more than the schema (e.g. a channel list against another parameter).  Listeners
    added with :meth:`on_change` get ``{name: new value}`` of the parameters that really
    changed, after a set succeeded.
    """

    def __init__(self, node, schema: Schema, check: Callable[[dict], str] | None = None):
        self.schema = schema
        self._check = check
        self._listeners: list = []
        for p in schema:
            default = list(p.default) if p.is_array else p.default
            node.declare_parameter(p.name, default, schema_descriptor(p))
        raw = {p.name: node.get_parameter(p.name).value for p in schema}
        try:
            self.values = schema.validate(raw)
        except ParameterError as exc:
            raise ValueError(str(exc)) from None
        reason = check(self.values) if check else ''
        if reason:
            raise ValueError(reason)
        node.add_on_set_parameters_callback(self._on_set)
        node.add_post_set_parameters_callback(self._after_set)

    def __getitem__(self, name: str):
        return self.values[name]

    def on_change(self, listener: Callable[[dict], None]) -> None:
        self._listeners.append(listener)

    def reason_to_refuse(self, changes: dict) -> str:
        """'' if ``changes`` ({name: value}) may be applied, else why not."""
        reason = self.schema.validate_change(changes, self.values)
        if not reason and self._check:
            merged = dict(self.values)
            for name, value in changes.items():
                if name in self.schema:
                    merged[name] = _plain(value)
            reason = self._check(merged)
        return reason

    def _on_set(self, params) -> SetParametersResult:
        changes = {p.name: _plain(p.value) for p in params if p.name in self.schema}
        reason = self.reason_to_refuse(changes) if changes else ''
        return SetParametersResult(successful=not reason, reason=reason)

    def _after_set(self, params) -> None:
        changed = {}
        for p in params:
            if p.name not in self.schema:
                continue
            value = self.schema.check(p.name, _plain(p.value))
            value = list(value) if isinstance(value, tuple) else value
            if self.values[p.name] != value:
                changed[p.name] = value
            self.values[p.name] = value
        for listener in self._listeners:
            listener(changed)


def _plain(value):
    """ROS array values (array.array, tuples) as lists; scalars unchanged."""
    if isinstance(value, (str, bytes, bool, int, float)) or value is None:
        return value
    return list(value)


def declare_schema(node, schema: Schema,
                   check: Callable[[dict], str] | None = None) -> SchemaParameters:
    """Declare every parameter of ``schema`` on ``node``; validated at start and on set.

    Raises ValueError (the node's main turns it into one line and exit status 2) when a
    start value breaks the schema; at run time a bad set is refused with the reason.
    """
    return SchemaParameters(node, schema, check)
