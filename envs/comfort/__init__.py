"""ISO 2631-1:1997 whole-body vibration toolkit: frequency weightings, streaming filters and metrics."""
