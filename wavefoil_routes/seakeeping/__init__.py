"""seakeeping."""
