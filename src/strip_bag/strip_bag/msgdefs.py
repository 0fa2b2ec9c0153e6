"""ROS 2 message definitions for MCAP schemas, read from the installed .msg/.json files.

The schema of a channel is the rosbag2 'ros2msg' text: the type's own .msg text, then for
each type it depends on a line of 80 '=', 'MSG: pkg/Type' and that type's text.  The type
hash (RIHS01) comes from the .json that rosidl installs beside each .msg.  No rclpy here.
"""

import functools
import json
import os
import sys
from pathlib import Path

SEPARATOR = '=' * 80


class MessageDefinitionError(LookupError):
    """A message type whose definition files cannot be found."""


def share_dirs() -> list[Path]:
    """The share/ folders to search: AMENT_PREFIX_PATH entries, then this Python's prefix."""
    prefixes = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    prefixes.append(sys.prefix)
    seen, dirs = set(), []
    for prefix in prefixes:
        share = Path(prefix) / 'share'
        if share not in seen and share.is_dir():
            seen.add(share)
            dirs.append(share)
    return dirs


def split_type(type_name: str) -> tuple[str, str, str]:
    """'sensor_msgs/msg/JointState' (or 'sensor_msgs/JointState') -> (pkg, 'msg', Name)."""
    parts = type_name.split('/')
    if len(parts) == 2:
        return parts[0], 'msg', parts[1]
    if len(parts) == 3 and parts[1] == 'msg':
        return parts[0], parts[1], parts[2]
    raise MessageDefinitionError(f'not a message type name: {type_name!r}')


def _find(pkg: str, name: str, suffix: str) -> Path:
    for share in share_dirs():
        path = share / pkg / 'msg' / f'{name}{suffix}'
        if path.is_file():
            return path
    raise MessageDefinitionError(
        f'no definition for {pkg}/msg/{name}{suffix} under '
        f'{", ".join(str(d) for d in share_dirs())} (set AMENT_PREFIX_PATH)')


@functools.lru_cache(maxsize=None)
def msg_text(type_name: str) -> str:
    """The .msg text of one type."""
    pkg, _, name = split_type(type_name)
    return _find(pkg, name, '.msg').read_text()


@functools.lru_cache(maxsize=None)
def _type_json(type_name: str) -> dict:
    pkg, _, name = split_type(type_name)
    return json.loads(_find(pkg, name, '.json').read_text())


def dependencies(type_name: str) -> list[str]:
    """Every type the message refers to, directly or not, as 'pkg/msg/Name'."""
    info = _type_json(type_name)
    refs = info['type_description_msg'].get('referenced_type_descriptions', [])
    return [ref['type_name'] for ref in refs]


@functools.lru_cache(maxsize=None)
def schema_text(type_name: str) -> str:
    """Full 'ros2msg' definition of a type with its dependencies (rosbag2 layout)."""
    pkg, kind, name = split_type(type_name)
    parts = [msg_text(f'{pkg}/{kind}/{name}').rstrip('\n')]
    for dep in dependencies(f'{pkg}/{kind}/{name}'):
        dpkg, _, dname = split_type(dep)
        parts.append(f'{SEPARATOR}\nMSG: {dpkg}/{dname}\n{msg_text(dep).rstrip(chr(10))}')
    return '\n'.join(parts) + '\n'


@functools.lru_cache(maxsize=None)
def type_hash(type_name: str) -> str:
    """RIHS01 type hash of the type ('RIHS01_<64 hex>')."""
    pkg, kind, name = split_type(type_name)
    full = f'{pkg}/{kind}/{name}'
    for entry in _type_json(full).get('type_hashes', []):
        if entry['type_name'] == full:
            return entry['hash_string']
    raise MessageDefinitionError(f'no type hash for {full}')
