"""Parameter schemas as data: one declaration per node parameter, ROS-free.

Like ``generate_parameter_library`` for C++ nodes, each node lists its parameters once
(:class:`Param`: name, type, default, unit, description, range, choices, array length,
read-only or dynamic) in a :class:`Schema`.  From it come the ROS ParameterDescriptors
(``strip_ros_common.params.declare_schema``), the validation on set, the ranges the
core settings objects check (:meth:`Schema.check`), the parameter tables in ``docs/``
(:meth:`Schema.markdown_table`, written by ``python -m strip_model.schema_docs``) and the
launcher's refusal of a misspelt name (:meth:`Schema.unknown_names`).

A rule that involves several parameters (a filter below the Nyquist frequency, a
minimum below a maximum) is a :class:`Rule`; :meth:`Schema.validate` checks the values
one by one, then every rule, and raises :class:`ParameterError` naming the parameter,
the value and the rule, so the message says what to change.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Mapping

SCALAR_TYPES = ('bool', 'int', 'float', 'str')
ARRAY_TYPES = ('bool[]', 'int[]', 'float[]', 'str[]')
TYPES = SCALAR_TYPES + ARRAY_TYPES
_ROS_TYPE_NAMES = {'bool': 'bool', 'int': 'int', 'float': 'double', 'str': 'string',
                   'bool[]': 'bool[]', 'int[]': 'int[]', 'float[]': 'double[]',
                   'str[]': 'string[]'}


class ParameterError(ValueError):
    """A parameter value breaks its schema; ``name`` is the parameter (or '')."""

    def __init__(self, message: str, name: str = ''):
        super().__init__(message)
        self.name = name


def interval_text(low=None, high=None, low_open=False, high_open=False, unit='') -> str:
    """'[0, 50000] N/m', '(0, 1000] N', '[1, inf)': an interval with its unit."""
    lo = '-inf' if low is None else _number_text(low)
    hi = 'inf' if high is None else _number_text(high)
    left = '(' if low_open or low is None else '['
    right = ')' if high_open or high is None else ']'
    suffix = f' {unit}' if unit and unit != '-' else ''
    return f'{left}{lo}, {hi}{right}{suffix}'


def check_number(name: str, value, low: float | None = None, high: float | None = None,
                 low_open: bool = False, high_open: bool = False, unit: str = '',
                 integer: bool = False, why: str = ''):
    """The one range check of the project: ``value`` as float (int if ``integer``).

    Raises ParameterError naming ``name``, the value and the interval (and ``why``, the
    meaning of the quantity, when given).  Booleans and non-finite values never pass.
    """
    if integer:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParameterError(f'{name} must be an integer, got {value!r}', name)
        out = int(value)
    else:
        if isinstance(value, (bool, str, bytes)):
            raise ParameterError(f'{name} must be a number, got {value!r}', name)
        try:
            out = float(value)
        except (TypeError, ValueError):
            raise ParameterError(f'{name} must be a number, got {value!r}', name) from None
        if not math.isfinite(out):
            raise ParameterError(f'{name} must be finite, got {value!r}', name)
    if ((low is not None and (out < low or (low_open and out == low)))
            or (high is not None and (out > high or (high_open and out == high)))):
        suffix = f' {unit}' if unit and unit != '-' else ''
        reason = f' ({why})' if why else ''
        raise ParameterError(f'{name} = {value!r}{suffix} is out of range: must be in '
                             f'{interval_text(low, high, low_open, high_open, unit)}'
                             f'{reason}', name)
    return out


def _type_of(default) -> str:
    if isinstance(default, bool):
        return 'bool'
    if isinstance(default, int):
        return 'int'
    if isinstance(default, float):
        return 'float'
    if isinstance(default, str):
        return 'str'
    if isinstance(default, (list, tuple)) and default:
        return _type_of(default[0]) + '[]'
    raise TypeError(f'cannot infer the type of default {default!r}: give type=')


def _number_text(v: float) -> str:
    if isinstance(v, int):
        return str(v)
    if v == math.pi:
        return 'pi'
    if v == -math.pi:
        return '-pi'
    if v == 2 * math.pi:
        return '2 pi'
    if v == -2 * math.pi:
        return '-2 pi'
    return f'{v:g}'


@dataclass(frozen=True)
class Param:
    """One parameter: its name, default, unit and the rules a value must keep.

    ``low``/``high`` bound a number (for an array: each element); ``low_open`` /
    ``high_open`` make that end exclusive.  ``choices`` lists the allowed values of a
    string (or number).  ``length`` fixes the length of an array.  ``read_only``: set at
    start only (structural); otherwise it may change at run time (dynamic).  ``field``
    names the core settings field it feeds (default: the name with '.' -> '_').
    """

    name: str
    default: Any
    description: str
    unit: str = ''
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple = ()
    length: int | None = None
    read_only: bool = False
    type: str = ''
    field: str = ''

    def __post_init__(self) -> None:
        kind = self.type or _type_of(self.default)
        if kind not in TYPES:
            raise TypeError(f'{self.name}: unknown type {kind!r} (one of {TYPES})')
        object.__setattr__(self, 'type', kind)
        object.__setattr__(self, 'choices', tuple(self.choices))
        if not self.field:
            object.__setattr__(self, 'field', self.name.replace('.', '_'))
        if isinstance(self.default, list):
            object.__setattr__(self, 'default', tuple(self.default))
        self.validate(self.default)  # a default that breaks its own rule is a bug

    # --- description ---------------------------------------------------------------
    @property
    def is_array(self) -> bool:
        return self.type.endswith('[]')

    @property
    def item_type(self) -> str:
        return self.type[:-2] if self.is_array else self.type

    @property
    def ros_type(self) -> str:
        name = _ROS_TYPE_NAMES[self.type]
        return name.replace('[]', f'[{self.length}]') if self.length else name

    def range_text(self) -> str:
        """The rule as text: '[0, 50000] N/m', '(0, 1000] N', 'ideal, electromagnet'."""
        text = self.item_range_text()
        if self.is_array:
            count = f'{self.length} values' if self.length else 'a list'
            text = f'{count}, each {text}' if text else count
        return text

    def item_range_text(self) -> str:
        """The rule of one value (of each element for an array)."""
        if self.choices:
            return ', '.join(f'`{c}`' if isinstance(c, str) else f'{c:g}'
                             for c in self.choices)
        if self.low is None and self.high is None:
            return ''
        return interval_text(self.low, self.high, self.low_open, self.high_open, self.unit)

    def default_text(self) -> str:
        return _value_text(self.default)

    # --- validation ------------------------------------------------------------------
    def _item(self, value, where: str):
        kind = self.item_type
        if kind == 'bool':
            if not isinstance(value, bool):
                raise ParameterError(f'{where} must be true or false, got {value!r}', self.name)
            return value
        if kind == 'str':
            if not isinstance(value, str):
                raise ParameterError(f'{where} must be a string, got {value!r}', self.name)
            out = value
        else:
            if self.choices:
                if value not in self.choices:
                    raise ParameterError(f'{where} must be one of {list(self.choices)}, got '
                                         f'{value!r}', self.name)
            return check_number(where, value, self.low, self.high, self.low_open,
                                self.high_open, self.unit, integer=kind == 'int',
                                why=self.description)
        if self.choices and out not in self.choices:
            near = difflib.get_close_matches(out, [str(c) for c in self.choices], n=1)
            hint = f' (did you mean {near[0]!r}?)' if near else ''
            raise ParameterError(f'{where} must be one of {list(self.choices)}, got '
                                 f'{value!r}{hint}', self.name)
        return out

    def validate_item(self, value, label: str = ''):
        """One element of an array parameter (or the scalar value), checked."""
        return self._item(value, label or self.name)

    def validate(self, value, label: str = ''):
        """The value coerced to the parameter's type; ParameterError naming the rule.

        ``label`` replaces the parameter name in the message (a core settings field).
        """
        where = label or self.name
        if not self.is_array:
            return self._item(value, where)
        if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
            raise ParameterError(f'{where} must be a list ({self.range_text()}), got '
                                 f'{value!r}', self.name)
        items = list(value)
        if self.length is not None and len(items) != self.length:
            raise ParameterError(f'{where} must have {self.length} values, got {len(items)}: '
                                 f'{items!r}', self.name)
        return tuple(self._item(v, f'{where}[{i}]') for i, v in enumerate(items))


def _value_text(value) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, str):
        return f'`{value}`' if value else "`''`"
    if isinstance(value, float):
        return f'{value:g}'
    if isinstance(value, (list, tuple)):
        return '[' + ', '.join(_value_text(v).strip('`') for v in value) + ']'
    return str(value)


@dataclass(frozen=True)
class Rule:
    """A rule over several parameters: ``check(values)`` returns '' or the reason.

    ``names`` are the parameters it reads (a set that touches none of them skips it);
    ``text`` is the rule for the docs.
    """

    names: tuple
    text: str
    check: Callable[[Mapping], str]


@dataclass
class Schema:
    """The parameters of one node (``node`` is its executable / default node name)."""

    node: str
    params: tuple
    rules: tuple = ()
    _by_name: dict = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.params = tuple(self.params)
        self.rules = tuple(self.rules)
        self._by_name = {}
        for p in self.params:
            if p.name in self._by_name:
                raise ValueError(f'{self.node}: parameter {p.name} declared twice')
            self._by_name[p.name] = p
        problems = self.problems(self.defaults())
        if problems:
            raise ValueError(f'{self.node}: the defaults break a rule: {problems[0]}')

    # --- lookup ----------------------------------------------------------------------
    def __iter__(self):
        return iter(self.params)

    def __contains__(self, name) -> bool:
        return name in self._by_name

    def __getitem__(self, name: str) -> Param:
        try:
            return self._by_name[name]
        except KeyError:
            raise ParameterError(self.unknown_message(name), name) from None

    def __len__(self) -> int:
        return len(self.params)

    @property
    def names(self) -> list[str]:
        return [p.name for p in self.params]

    def by_field(self, field_name: str) -> Param:
        for p in self.params:
            if p.field == field_name:
                return p
        raise KeyError(f'{self.node}: no parameter feeds the field {field_name!r}')

    def defaults(self) -> dict:
        """{name: default}; arrays as lists (as ROS hands them over)."""
        return {p.name: list(p.default) if p.is_array else p.default for p in self.params}

    def read_only(self) -> list[str]:
        return [p.name for p in self.params if p.read_only]

    def dynamic(self) -> list[str]:
        return [p.name for p in self.params if not p.read_only]

    # --- names -----------------------------------------------------------------------
    def nearest(self, name: str) -> str | None:
        """The declared name closest to a misspelt one (difflib), or None."""
        near = difflib.get_close_matches(name, self.names, n=1, cutoff=0.6)
        if not near:  # a bare leaf ('amplitude_n') or a wrong prefix ('ecc.amplitude_n')
            leaf = name.rsplit('.', 1)[-1]
            near = [n for n in self.names if n.rsplit('.', 1)[-1] == leaf][:1]
        return near[0] if near else None

    def unknown_message(self, name: str) -> str:
        near = self.nearest(name)
        hint = f'; did you mean {near!r}?' if near else \
            f' (parameters: {", ".join(self.names)})'
        return f'{self.node} has no parameter {name!r}{hint}'

    def unknown_names(self, names: Iterable[str]) -> list[str]:
        """A message per name the schema does not declare (with the nearest valid one)."""
        return [self.unknown_message(n) for n in names if n not in self._by_name]

    # --- validation ------------------------------------------------------------------
    def check(self, name: str, value, label: str = ''):
        """One value coerced and checked against its parameter; ParameterError if not."""
        return self[name].validate(value, label)

    def check_field(self, field_name: str, value, label: str = ''):
        """Check a core settings field by the parameter that feeds it."""
        p = self.by_field(field_name)
        return p.validate(value, label or field_name)

    def problems(self, values: Mapping) -> list[str]:
        """Every reason the values break a rule over several parameters."""
        out = []
        for rule in self.rules:
            if any(n not in values for n in rule.names):
                continue
            reason = rule.check(values)
            if reason:
                out.append(f'{reason} (rule: {rule.text})')
        return out

    def validate(self, values: Mapping, base: Mapping | None = None,
                 allow_unknown: bool = False) -> dict:
        """``values`` merged over ``base`` (default: the defaults), checked; the full set.

        Raises ParameterError at the first unknown name (with the nearest valid one),
        bad value or broken rule.
        """
        merged = dict(self.defaults() if base is None else base)
        for name, value in values.items():
            if name not in self._by_name:
                if allow_unknown:
                    continue
                raise ParameterError(self.unknown_message(name), name)
            checked = self.check(name, value)
            merged[name] = list(checked) if isinstance(checked, tuple) else checked
        problems = self.problems(merged)
        if problems:
            raise ParameterError(problems[0])
        return merged

    def validate_change(self, changes: Mapping, current: Mapping) -> str:
        """'' when ``changes`` may be applied to the running ``current`` set, else why."""
        for name in changes:
            if name in self._by_name and self._by_name[name].read_only:
                return f'{name} is read-only (set at start only)'
        try:
            self.validate({k: v for k, v in changes.items() if k in self._by_name},
                          base=current)
        except ParameterError as exc:
            return str(exc)
        return ''

    # --- docs ------------------------------------------------------------------------
    def markdown_table(self, read_only: bool | None = None) -> str:
        """The parameter table (all, or only the read-only / only the dynamic ones)."""
        rows = ['| name | type | default | range | meaning |', '|---|---|---|---|---|']
        for p in self.params:
            if read_only is not None and p.read_only != read_only:
                continue
            meaning = p.description.replace('|', '\\|')
            if read_only is None and p.read_only:
                meaning += ' (read-only)'
            default = p.default_text()
            if p.unit == 'N' and 'tension' in p.name:
                default += f' ({p.default / 9.80665:.0f} kgf)'
            rows.append(f'| `{p.name}` | {p.ros_type} | {default} | '
                        f'{p.range_text()} | {meaning} |')
        rules = [r for r in self.rules
                 if read_only is None or any(self[n].read_only == read_only
                                             for n in r.names)]
        if rules:
            rows.append('')
            rows.append('Rules over several parameters: ' + '; '.join(r.text for r in rules)
                        + '.')
        return '\n'.join(rows)


def same_quantity(param: Param, **changes) -> Param:
    """The same quantity (unit and range) under another name, default or text.

    One range per quantity: a node that takes a quantity another node declares uses
    its :class:`Param` through this instead of writing the range again.
    """
    if 'name' in changes and 'field' not in changes:
        changes['field'] = ''
    return dataclasses.replace(param, **changes)
