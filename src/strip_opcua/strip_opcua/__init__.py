"""OPC UA server of the strip stabilizer (docs/opcua.md)."""
