"""Fixtures of the OPC UA tests."""

import pytest
from opcua_helpers import write_users


@pytest.fixture
def opcua_dirs(tmp_path):
    return {'pki': tmp_path / 'pki', 'users': write_users(tmp_path / 'users.yaml'),
            'client': tmp_path / 'client'}
