"""The package version, kept apart so that ``tubejoin --version`` imports nothing heavy."""

__version__ = "0.1.0"
