"""Closed-loop scenario files (data; read through tririse.paths, docs/scenarios.md)."""
