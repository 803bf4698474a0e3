"""seastate."""
