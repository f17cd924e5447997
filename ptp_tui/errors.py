"""The one exception type for errors a user can cause (bad files, flags, robot sheets)."""


class PtpError(Exception):
    """A user-facing error: its message names the file, line or joint, and what to do."""


class WriteError(PtpError):
    """Results that could not be written (a full disk, no permission): exit 1, the earlier results intact."""
