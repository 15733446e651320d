"""Error types of the run log. Every message names the file and says what to do."""
from __future__ import annotations

from ..errors import AmbushPlannerError


class RunLogError(AmbushPlannerError):
    """A run log cannot be written or read (the CLI reports it and exits with code 2)."""


class UnreadableLogError(RunLogError):
    """A file is not a complete MCAP run log: missing, truncated, corrupt or of another format."""


class DefinitionNotFoundError(RunLogError):
    """No ``.msg``/``.srv`` file for a message type in the ament index (the run log cannot
    describe a channel of that type)."""


class LogWriteError(RunLogError):
    """A record could not be written (a full disk, a read-only or vanished directory); the
    message names the file, the reason and the free space left."""
