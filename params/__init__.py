"""Vehicle parameter files (data; read through tririse.paths)."""
