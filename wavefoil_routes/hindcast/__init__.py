"""hindcast."""
