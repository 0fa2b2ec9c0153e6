"""Shared fixtures: paper data, and ROS isolation (own random domain, localhost only)."""

import json
import os
from pathlib import Path

import pytest

from ros_domains import reserve_domain

DATA = Path(__file__).parent / 'data'
REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope='session')
def paper():
    """The paper's tables and equations (tests/data/paper-data.json)."""
    return json.loads((DATA / 'paper-data.json').read_text())


@pytest.fixture
def ros_domain_id(monkeypatch):
    """A ROS_DOMAIN_ID reserved for this test (ros_domains.py), with localhost-only
    discovery, set in os.environ."""
    reservation = reserve_domain()
    monkeypatch.setenv('ROS_DOMAIN_ID', str(reservation.domain_id))
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    monkeypatch.delenv('ROS_STATIC_PEERS', raising=False)
    yield reservation.domain_id
    reservation.release()


@pytest.fixture
def ros_env(ros_domain_id) -> dict:
    """Environment for child processes on this test's private domain."""
    env = dict(os.environ)
    env['PYTHONUNBUFFERED'] = '1'
    return env


@pytest.fixture
def rclpy_context(ros_domain_id):
    """A private, initialized rclpy context on the test's own domain."""
    import rclpy
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=ros_domain_id)
    try:
        yield context
    finally:
        rclpy.try_shutdown(context=context)
