"""The Foxglove layout in docs/foxglove/strip-line.json refers only to what the line has:
every panel placed, every plotted path a field of its topic's message type (or an output
of one of the layout's own scripts), every script reading graph topics.  (The keys the
gain script reads from /strip/schedule are checked on a running line in
tests/graph/test_live_view.py.)"""

import json
import re
from pathlib import Path

from strip_bag import msgdefs
from strip_ros_common import topics

LAYOUT = Path(__file__).resolve().parents[1] / 'docs' / 'foxglove' / 'strip-line.json'
TYPES = {topics.GAPS: 'sensor_msgs/msg/JointState',
         topics.FORCE_COMMAND: 'sensor_msgs/msg/JointState',
         topics.FORCE_APPLIED: 'sensor_msgs/msg/JointState',
         topics.TENSION: 'std_msgs/msg/Float64',
         topics.SCHEDULE: 'diagnostic_msgs/msg/DiagnosticStatus',
         topics.DIAGNOSTICS: 'diagnostic_msgs/msg/DiagnosticArray'}


def layout() -> dict:
    return json.loads(LAYOUT.read_text())


def leaves(node) -> list[str]:
    if isinstance(node, str):
        return [node]
    return leaves(node['first']) + leaves(node['second'])


def fields(type_name: str) -> dict[str, str]:
    """name -> type of the fields of a message type (constants left out)."""
    out = {}
    for line in msgdefs.msg_text(type_name).splitlines():
        parts = line.split('#', 1)[0].split()
        if len(parts) < 2 or '=' in line:
            continue
        out[parts[1]] = parts[0]
    return out


def scripts() -> dict[str, dict]:
    """output topic -> {inputs, keys of its Output type, source}."""
    out = {}
    for node in layout()['userNodes'].values():
        src = node['sourceCode']
        output = re.search(r'export const output = "([^"]+)"', src).group(1)
        inputs = json.loads(re.search(r'export const inputs = (\[[^\]]*\])', src).group(1))
        body = re.search(r'type Output = \{([^}]*)\}', src).group(1)
        keys = set(re.findall(r'(\w+)\s*:\s*number', body))
        out[output] = {'inputs': inputs, 'keys': keys, 'source': src}
    return out


def test_every_panel_is_placed_and_configured():
    data = layout()
    assert sorted(leaves(data['layout'])) == sorted(data['configById'])
    kinds = {panel.split('!')[0] for panel in data['configById']}
    assert kinds == {'Plot', 'DiagnosticSummary', 'DiagnosticStatusPanel'}
    plots = [c['title'] for k, c in data['configById'].items() if k.startswith('Plot!')]
    assert sum(t.startswith('gap ') for t in plots) == 5
    assert any('K_PPF' in t and 'K_crit' in t for t in plots)
    assert any('force' in t for t in plots) and any('tension' in t for t in plots)
    assert any('bow' in t for t in plots)


def test_every_plotted_path_is_a_field_of_its_topic_or_a_script_output():
    outputs = scripts()
    for key, config in layout()['configById'].items():
        if not key.startswith('Plot!'):
            continue
        for path in config['paths']:
            topic, _, rest = path['value'].partition('.')
            if topic in outputs:
                assert rest in outputs[topic]['keys'], path['value']
                continue
            assert topic in TYPES, path['value']
            match = re.fullmatch(r'(\w+)(?:\[(\d+)\])?', rest)
            assert match, path['value']
            field, index = match.group(1), match.group(2)
            kind = fields(TYPES[topic]).get(field)
            assert kind is not None, f'{path["value"]}: no field {field}'
            if index is not None:
                assert kind.endswith('[]') and int(index) < topics.N_CHANNELS, path['value']


def test_scripts_read_graph_topics_and_the_gap_names():
    for output, script in scripts().items():
        assert output.startswith('/studio_script/')
        assert set(script['inputs']) <= set(TYPES), script['inputs']
    bow = scripts()['/studio_script/bow']['source']
    used = set(re.findall(r'gap\("(\w+)"\)', bow))
    assert used == {'gap_1', 'gap_3', 'gap_5'} <= set(topics.gap_names())


def gain_script_keys() -> set[str]:
    """The /strip/schedule keys the gain script reads."""
    return set(re.findall(r'value\("(\w+)"\)', scripts()['/studio_script/gain_schedule']
                          ['source']))
