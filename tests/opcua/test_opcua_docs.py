"""docs/opcua.md is the interface contract: it names every node and method the server has."""

from pathlib import Path

from strip_opcua import model

DOC = (Path(__file__).resolve().parents[2] / 'docs' / 'opcua.md').read_text()


def _documented(path: tuple) -> str:
    p = '/'.join(path)
    if path[0] == 'Channels':
        p = p.replace(path[1], 'Channel*N*')
    elif path[0] == 'Alarms' and len(path) == 3:
        p = p.replace(path[1], '*A*', 1)
    elif path[0] == 'Health':
        p = p.replace(path[1], '*H*', 1)
    return f'`{p}`'


def test_every_variable_and_method_is_documented():
    missing = [v.path for v in model.VARIABLES if _documented(v.path) not in DOC]
    assert not missing, missing
    assert all(f'`{name}`' in DOC for name in model.METHODS)
    assert all(f'`{name}`' in DOC for name in model.ALARM_OBJECTS)
    assert all(f'`{name}`' in DOC for name in model.HEALTH_OBJECTS)
    assert all(f'`{code}`' in DOC for code in model.UNITS)
    assert model.NAMESPACE_URI in DOC and model.APPLICATION_URI in DOC
