"""Fixtures of the paper-analysis tests: single-threaded BLAS (as the CLI runs), shared
FE model and reductions through the analyses' caches."""

import pytest
from strip_model.paper import context


@pytest.fixture(scope='session', autouse=True)
def single_thread_blas():
    previous = context.set_blas_threads(1)
    yield
    context.restore_blas_threads(previous)
