// Independent OPC UA client (node-opcua) for test_opcua_graph.py: reads a few values of
// the strip stabilizer over Basic256Sha256 Sign & Encrypt with a login, prints JSON.
// usage: node node_opcua_read.js URL CERT.pem KEY.pem APP_URI USER PASSWORD NAMESPACE_URI
const {
  OPCUAClient, MessageSecurityMode, SecurityPolicy, AttributeIds, UserTokenType,
} = require('node-opcua-client');

async function main() {
  const [url, cert, key, appUri, user, password, nsUri] = process.argv.slice(2);
  const client = OPCUAClient.create({
    applicationName: 'strip-stabilizer node-opcua test', applicationUri: appUri,
    securityMode: MessageSecurityMode.SignAndEncrypt,
    securityPolicy: SecurityPolicy.Basic256Sha256,
    certificateFile: cert, privateKeyFile: key, endpointMustExist: false,
    connectionStrategy: { maxRetry: 3, initialDelay: 500, maxDelay: 2000 },
  });
  await client.connect(url);
  const session = await client.createSession({ type: UserTokenType.UserName, userName: user,
                                               password });
  const namespaces = await session.readNamespaceArray();
  const ns = namespaces.indexOf(nsUri);
  if (ns < 0) throw new Error(`namespace ${nsUri} not served: ${namespaces}`);
  const id = (path) => `ns=${ns};s=StripStabilizer.${path}`;
  const read = async (path) => {
    const dv = await session.read({ nodeId: id(path), attributeId: AttributeIds.Value });
    if (!dv.statusCode.isGood()) throw new Error(`${path}: ${dv.statusCode.toString()}`);
    return dv.value.value;
  };
  const out = {
    State: await read('Line.State'),
    KPpf: await read('Scheduler.KPpf'),
    Width: await read('Line.Width'),
    Margin: await read('Scheduler.Margin'),
    TensionUnitId: (await read('Line.Tension.EngineeringUnits')).unitId,
  };
  await session.close();
  await client.disconnect();
  console.log('RESULT ' + JSON.stringify(out));
}

main().catch((err) => { console.error(err.stack || String(err)); process.exit(1); });
