"""Shared fixtures: paper data, and ROS isolation (own random domain, localhost only)."""

import json
import os
import random
from pathlib import Path

import pytest

DATA = Path(__file__).parent / 'data'
REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope='session')
def paper():
    """The paper's tables and equations (tests/data/paper-data.json)."""
    return json.loads((DATA / 'paper-data.json').read_text())


def _free_domain_id() -> int:
    # Fast DDS maps domains 0..232 to ports; 1..100 keeps clear of 0 (the default).
    return random.SystemRandom().randint(1, 100)


@pytest.fixture
def ros_domain_id(monkeypatch) -> int:
    """A random ROS_DOMAIN_ID with localhost-only discovery, set in os.environ."""
    domain = _free_domain_id()
    monkeypatch.setenv('ROS_DOMAIN_ID', str(domain))
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    monkeypatch.delenv('ROS_STATIC_PEERS', raising=False)
    return domain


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
