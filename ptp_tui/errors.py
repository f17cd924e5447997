"""The one exception type for errors a user can cause (bad files, flags, robot sheets)."""


class PtpError(Exception):
    """A user-facing error: its message names the file, line or joint, and what to do."""
