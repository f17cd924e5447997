"""JSON documents for the terminal: indented, with a list of records (dicts without lists) one record per line.

Python's indenting encoder is pure Python; one line per record uses the C encoder, so a
plan of 200,000 segments prints in about a second, and each segment stays one readable line.
"""

from __future__ import annotations

import json
from typing import Any

ENCODE = json.JSONEncoder().encode  # the C encoder, set up once


def dumps(value: Any, level: int = 0) -> str:
    """`value` as JSON indented by two spaces a level (a tuple as a list); a list of records holds one compact record
    per line."""
    pad, inner = "  " * level, "  " * (level + 1)
    if isinstance(value, dict) and value:
        items = [f"{inner}{json.dumps(str(k))}: {dumps(v, level + 1)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + f"\n{pad}}}"
    if isinstance(value, (list, tuple)) and value:
        if _record(value[0]):  # the rows of a table: every one is alike
            items = [inner + ENCODE(v) for v in value]
        else:
            items = [inner + dumps(v, level + 1) for v in value]
        return "[\n" + ",\n".join(items) + f"\n{pad}]"
    return json.dumps(value)


def _record(value: Any) -> bool:
    """A dict of plain values or of dicts of them: one row of a table, short enough for a line."""
    return isinstance(value, dict) and all(not isinstance(v, (list, tuple, dict)) or _record(v) for v in value.values())
