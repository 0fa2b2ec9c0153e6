"""strip_line: the launcher of the strip stabilizer line (docs/line.md)."""
