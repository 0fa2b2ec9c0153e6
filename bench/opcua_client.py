"""One OPC UA client for bench_graph.py: subscribes to every variable of the server.

    opcua_client.py URL CERT KEY USER PASSWORD SECONDS

Basic256Sha256 Sign & Encrypt, 100 ms publishing interval; prints one JSON line with the
notifications received per second.
"""

import asyncio
import json
import sys
import time

from asyncua import Client, ua
from asyncua.crypto.security_policies import SecurityPolicyBasic256Sha256


async def main(url, cert, key, user, password, seconds):
    client = Client(url, timeout=20)
    client.application_uri = 'urn:strip-stabilizer:bench-client'
    client.set_user(user)
    client.set_password(password)
    await client.set_security(SecurityPolicyBasic256Sha256, cert, key,
                              mode=ua.MessageSecurityMode.SignAndEncrypt)
    count = [0]

    class Handler:
        def datachange_notification(self, node, val, data):
            count[0] += 1

    end = time.monotonic() + 60  # the server may still be starting: retry the connection
    while True:
        try:
            await client.connect()
            break
        except OSError:
            if time.monotonic() > end:
                raise
            await asyncio.sleep(0.5)
    try:
        idx = await client.get_namespace_index('http://strip-stabilizer.invalid/UA/'
                                               'StripStabilizer/')
        root = await client.nodes.objects.get_child(f'{idx}:StripStabilizer')
        variables = []

        async def walk(node):
            for child in await node.get_children(refs=ua.ObjectIds.HasComponent):
                cls = await child.read_node_class()
                if cls == ua.NodeClass.Variable:
                    variables.append(child)
                elif cls == ua.NodeClass.Object:
                    await walk(child)
        await walk(root)
        sub = await client.create_subscription(100, Handler())
        await sub.subscribe_data_change(variables, sampling_interval=100)
        t0 = time.monotonic()
        await asyncio.sleep(seconds)
        print(json.dumps({'variables': len(variables),
                          'notifications_per_s': round(count[0] / (time.monotonic() - t0), 1)}),
              flush=True)
    finally:
        await client.disconnect()


if __name__ == '__main__':
    url, cert, key, user, password, seconds = sys.argv[1:7]
    asyncio.run(main(url, cert, key, user, password, float(seconds)))
