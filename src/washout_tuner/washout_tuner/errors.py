"""The tuner's errors that reach a user as one line ``TOOL: error: …`` and exit 2."""
from __future__ import annotations


class ToolError(Exception):
    """Bad input or an unusable environment, with a one-line reason."""


class UsageError(ToolError):
    """Arguments or files that do not fit together."""


class BagError(ToolError):
    """A bag that cannot be used."""


class LiveError(ToolError):
    """The running graph did not answer as a live evaluation needs."""
