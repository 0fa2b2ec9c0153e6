"""Helpers for the OPC UA tests: a free port, user file, client certificates (imported by
tests/opcua and tests/graph/test_opcua_graph.py)."""

import socket
from pathlib import Path



def free_port() -> int:
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


PASSWORDS = {'hmi': ('viewer', 'viewer-pass-1'), 'plc': ('operator', 'operator-pass-1')}


def write_users(path: Path) -> Path:
    from strip_opcua.users import UserStore
    store = UserStore()
    for name, (role, password) in PASSWORDS.items():
        store.add(name, role, password)
    store.save(path)
    return path


async def client_certificate(folder: Path, uri: str = 'urn:strip-stabilizer:test-client'):
    """(cert.der, key.pem) of a self-signed client certificate for uri."""
    from asyncua.crypto.cert_gen import setup_self_signed_certificate
    from cryptography.x509.oid import ExtendedKeyUsageOID
    folder.mkdir(parents=True, exist_ok=True)
    cert, key = folder / 'client_cert.der', folder / 'client_key.pem'
    await setup_self_signed_certificate(key, cert, uri, 'localhost',
                                        [ExtendedKeyUsageOID.CLIENT_AUTH],
                                        {'commonName': 'test client'})
    return cert, key


async def secure_client(url: str, cert: Path, key: Path, user: str | None, password: str | None,
                        uri: str = 'urn:strip-stabilizer:test-client'):
    """An asyncua Client for Basic256Sha256 SignAndEncrypt with a login (not connected)."""
    from asyncua import Client
    from asyncua.crypto.security_policies import SecurityPolicyBasic256Sha256
    from asyncua import ua
    client = Client(url, timeout=30)
    client.application_uri = uri
    if user is not None:
        client.set_user(user)
        client.set_password(password)
    await client.set_security(SecurityPolicyBasic256Sha256, str(cert), str(key),
                              mode=ua.MessageSecurityMode.SignAndEncrypt)
    return client
