"""Fixtures of the paper-analysis tests.

Single-threaded BLAS (as the CLI runs).  ``paper_report`` runs the whole
``strip-analyze report`` command once per session into a temporary folder; the number
tests read its complete results (results-full.json), so the suite pays for the analyses
once.
"""

import json

import pytest
from strip_model.paper import cli, context


@pytest.fixture(scope='session', autouse=True)
def single_thread_blas():
    previous = context.set_blas_threads(1)
    yield
    context.restore_blas_threads(previous)


@pytest.fixture(scope='session')
def paper_report(tmp_path_factory):
    """(folder, full results by part) of one end-to-end `strip-analyze report` run."""
    out = tmp_path_factory.mktemp('paper-report')
    code = cli.main(['report', '--out', str(out), '--no-progress', '--full-json'])
    assert code == 0
    return out, json.loads((out / 'results-full.json').read_text())
