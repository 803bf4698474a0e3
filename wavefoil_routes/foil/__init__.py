"""foil."""
