"""OPC UA logins: a user file with roles and scrypt password hashes (no ROS, no asyncua).

The file (YAML, default ``<opcua.pki_dir>/../users.yaml``) maps user names to a role and
a hash; passwords are never stored::

    users:
      hmi:  {role: viewer,   password: 'scrypt$16384$8$1$<salt hex>$<hash hex>'}
      plc:  {role: operator, password: 'scrypt$16384$8$1$<salt hex>$<hash hex>'}

Roles: ``viewer`` browses, reads and subscribes; ``operator`` also calls methods (the
operator commands, SetStripData).  A plant adds a user with::

    strip-opcua-user add NAME --role operator --file users.yaml   # asks for the password
    strip-opcua-user list --file users.yaml
    strip-opcua-user remove NAME --file users.yaml
"""

from __future__ import annotations

import argparse
import getpass
import hashlib
import hmac
import os
import sys
from pathlib import Path

import yaml

ROLES = ('viewer', 'operator')
_N, _R, _P = 2 ** 14, 8, 1
MIN_PASSWORD = 8


class UserFileError(ValueError):
    """The user file is invalid; the message names the file and entry."""


def hash_password(password: str, salt: bytes | None = None) -> str:
    """'scrypt$N$r$p$salt$hash' of a password (hashlib.scrypt, 16-byte salt)."""
    salt = os.urandom(16) if salt is None else salt
    digest = hashlib.scrypt(password.encode(), salt=salt, n=_N, r=_R, p=_P, dklen=32)
    return f'scrypt${_N}${_R}${_P}${salt.hex()}${digest.hex()}'


def verify_password(password: str, stored: str) -> bool:
    """True when the password matches the stored hash (constant-time comparison)."""
    try:
        kind, n, r, p, salt, digest = stored.split('$')
        if kind != 'scrypt':
            return False
        got = hashlib.scrypt(password.encode(), salt=bytes.fromhex(salt), n=int(n), r=int(r),
                             p=int(p), dklen=len(bytes.fromhex(digest)))
    except (ValueError, TypeError):
        return False
    return hmac.compare_digest(got, bytes.fromhex(digest))


class UserStore:
    """Users and roles loaded from the user file."""

    def __init__(self, users: dict[str, tuple[str, str]] | None = None):
        self.users = dict(users or {})  # name -> (role, hash)

    @classmethod
    def load(cls, path: Path) -> 'UserStore':
        path = Path(path)
        if not path.exists():
            return cls()
        try:
            data = yaml.safe_load(path.read_text()) or {}
        except yaml.YAMLError:
            raise UserFileError(f'{path}: not valid YAML') from None
        entries = data.get('users') or {}
        if not isinstance(entries, dict):
            raise UserFileError(f'{path}: users: must be a mapping of name -> entry')
        users = {}
        for name, entry in entries.items():
            if not isinstance(entry, dict) or entry.get('role') not in ROLES or \
                    not str(entry.get('password', '')).startswith('scrypt$'):
                raise UserFileError(f'{path}: user {name!r} needs role ({" | ".join(ROLES)}) '
                                    'and a scrypt password hash (use strip-opcua-user add)')
            users[str(name)] = (entry['role'], entry['password'])
        return cls(users)

    def save(self, path: Path) -> None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        doc = {'users': {n: {'role': r, 'password': h} for n, (r, h) in sorted(
            self.users.items())}}
        tmp = path.with_suffix('.tmp')
        tmp.write_text('# OPC UA users of the strip stabilizer (strip-opcua-user)\n' +
                       yaml.safe_dump(doc, sort_keys=False))
        os.chmod(tmp, 0o600)
        tmp.replace(path)

    def add(self, name: str, role: str, password: str) -> None:
        if role not in ROLES:
            raise UserFileError(f'role must be one of {ROLES}, got {role!r}')
        if not name or any(c.isspace() for c in name):
            raise UserFileError(f'user name must be non-empty without spaces, got {name!r}')
        if len(password) < MIN_PASSWORD:
            raise UserFileError(f'password must have at least {MIN_PASSWORD} characters')
        self.users[name] = (role, hash_password(password))

    def role_of(self, name: str | None, password: str | None) -> str | None:
        """The user's role when name and password match, else None."""
        if name is None or password is None or name not in self.users:
            return None
        role, stored = self.users[name]
        return role if verify_password(password, stored) else None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog='strip-opcua-user',
                                 description='Manage the OPC UA logins of the strip stabilizer.')
    ap.add_argument('--file', default='opcua/users.yaml', help='user file (default: '
                    "opcua/users.yaml, the server's default)")
    sub = ap.add_subparsers(dest='command', required=True)
    add = sub.add_parser('add', help='add or replace a user (asks for the password)')
    add.add_argument('name')
    add.add_argument('--role', choices=ROLES, required=True)
    add.add_argument('--password-stdin', action='store_true',
                     help='read the password from standard input (scripts)')
    rm = sub.add_parser('remove', help='remove a user')
    rm.add_argument('name')
    sub.add_parser('list', help='list users and roles')
    args = ap.parse_args(argv)
    path = Path(args.file)
    try:
        store = UserStore.load(path)
        if args.command == 'list':
            for name, (role, _) in sorted(store.users.items()):
                print(f'{name}\t{role}')
            return 0
        if args.command == 'remove':
            if store.users.pop(args.name, None) is None:
                print(f'strip-opcua-user: no user {args.name!r} in {path}', file=sys.stderr)
                return 2
            store.save(path)
            return 0
        if args.password_stdin:
            password = sys.stdin.readline().rstrip('\n')
        else:
            password = getpass.getpass(f'password for {args.name}: ')
            if getpass.getpass('again: ') != password:
                print('strip-opcua-user: the passwords differ', file=sys.stderr)
                return 2
        store.add(args.name, args.role, password)
        store.save(path)
        print(f'strip-opcua-user: {args.name} ({args.role}) saved in {path}')
        return 0
    except UserFileError as exc:
        print(f'strip-opcua-user: {exc}', file=sys.stderr)
        return 2


if __name__ == '__main__':
    raise SystemExit(main())
