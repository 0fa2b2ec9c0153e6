"""Health levels of the graph's statuses, as diagnostic_msgs/DiagnosticStatus numbers them."""

OK, WARN, ERROR, STALE = 0, 1, 2, 3
LEVEL_NAMES = {OK: 'OK', WARN: 'WARN', ERROR: 'ERROR', STALE: 'STALE'}
