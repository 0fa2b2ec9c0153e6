"""Write (or check) the parameter tables of docs/*.md from the node schemas.

    python -m strip_model.schema_docs docs            # rewrite the tables in place
    python -m strip_model.schema_docs --check docs    # exit 1 and name the stale tables

A table sits between two marker lines::

    <!-- BEGIN parameters strip_sim read-only (python -m strip_model.schema_docs) -->
    ...
    <!-- END parameters -->

with the node (``strip_sim``, ``strip_ppf_controller``, ``gain_scheduler``,
``strip_scenario``, ``strip_status``) and the selection (``all``, ``read-only``, ``dynamic``).
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from .controller_schema import CONTROLLER_SCHEMA
from .plant_schema import PLANT_SCHEMA
from .scenario_schema import SCENARIO_SCHEMA
from .scheduler_schema import SCHEDULER_SCHEMA
from .status_schema import STATUS_SCHEMA

SCHEMAS = {s.node: s for s in (PLANT_SCHEMA, CONTROLLER_SCHEMA, SCHEDULER_SCHEMA,
                               SCENARIO_SCHEMA, STATUS_SCHEMA)}
DOCS = ('plant.md', 'controller.md', 'scheduler.md', 'status.md')
_SELECTIONS = {'all': None, 'read-only': True, 'dynamic': False}
_BLOCK = re.compile(r'(<!-- BEGIN parameters (\S+) (\S+) \(python -m strip_model.schema_docs'
                    r'\) -->\n)(.*?)(<!-- END parameters -->)', re.S)


def table(node: str, selection: str = 'all') -> str:
    """The generated table of one node ('all', 'read-only' or 'dynamic' parameters)."""
    if node not in SCHEMAS:
        raise ValueError(f'unknown node {node!r} (one of {sorted(SCHEMAS)})')
    if selection not in _SELECTIONS:
        raise ValueError(f'unknown selection {selection!r} (one of {sorted(_SELECTIONS)})')
    return SCHEMAS[node].markdown_table(read_only=_SELECTIONS[selection])


def render(text: str) -> str:
    """``text`` with every marked table regenerated."""
    return _BLOCK.sub(lambda m: m.group(1) + table(m.group(2), m.group(3)) + '\n'
                      + m.group(5), text)


def blocks(text: str) -> list[tuple[str, str]]:
    """(node, selection) of every marked table in ``text``."""
    return [(m.group(2), m.group(3)) for m in _BLOCK.finditer(text)]


def stale(docs_dir) -> list[str]:
    """The docs files whose tables differ from the schemas (or that have no table)."""
    out = []
    for name in DOCS:
        path = Path(docs_dir) / name
        text = path.read_text()
        if not blocks(text) or render(text) != text:
            out.append(str(path))
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog='python -m strip_model.schema_docs',
                                     description=__doc__.splitlines()[0])
    parser.add_argument('docs_dir', nargs='?', default='docs')
    parser.add_argument('--check', action='store_true',
                        help='only check: exit 1 naming the files whose tables are stale')
    args = parser.parse_args(argv)
    if args.check:
        bad = stale(args.docs_dir)
        for path in bad:
            print(f'{path}: parameter table differs from the schema (regenerate with '
                  f'python -m strip_model.schema_docs {args.docs_dir})', file=sys.stderr)
        return 1 if bad else 0
    for name in DOCS:
        path = Path(args.docs_dir) / name
        text = path.read_text()
        new = render(text)
        if new != text:
            path.write_text(new)
            print(f'updated {path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
