"""Exceptions that the CLI maps to exit codes.

``UserInputError`` (exit 2) is bad usage, a bad config or bad input data: the message is one line
that names the file, key, variable, position or time at fault. ``ModelError`` (exit 1) is a runtime
failure of a computation that was given valid input.
"""

from __future__ import annotations


class WavefoilError(Exception):
    """Base class of the package's own errors."""


class UserInputError(WavefoilError, ValueError):
    """Bad configuration, option or input data (CLI exit code 2)."""


class ConfigError(UserInputError):
    """A configuration file that is missing, malformed or out of range."""


class HindcastError(UserInputError):
    """A hindcast file or field that cannot serve the request (missing variable, off grid...)."""


class ModelError(WavefoilError, RuntimeError):
    """A computation failed on valid input (CLI exit code 1)."""


class NotImplementedPhysicsError(ModelError, NotImplementedError):
    """A requested model is not implemented yet; raised instead of returning a placeholder."""
