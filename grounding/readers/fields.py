"""Reading fields out of parsed files with errors that name the file, the place and the field."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

from activitykg.errors import RecordingError

#: A JSON escape of a UTF-16 surrogate: most are halves of a pair (an emoji), which JSON decodes whole.
_SURROGATE = re.compile(r"\\u[dD][89a-fA-F][0-9a-fA-F]{2}")

_TYPE_NAMES = {int: "an integer", float: "a number", str: "a string", list: "a list", dict: "an object",
               bool: "true or false"}


def load_json(path: Path) -> Any:
    """Parse a JSON file; a syntax error or an unreadable file becomes a :class:`RecordingError`."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise RecordingError(path, f"cannot be read ({err.__class__.__name__}: {err})") from None
    if not text.strip():
        raise RecordingError(path, "is empty (expected JSON)")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise RecordingError(path, f"is not valid JSON: {err.msg}",
                             where=f"line {err.lineno} column {err.colno}") from None
    except ValueError as err:  # e.g. an integer of more digits than Python converts
        raise RecordingError(path, f"is not JSON this reader can take: {err}") from None
    except RecursionError:
        raise RecordingError(path, "is nested too deeply to be a recording (expected JSON a few levels deep)") from None
    if _SURROGATE.search(text):
        try:
            json.dumps(data, ensure_ascii=False).encode("utf-8")
        except UnicodeEncodeError as err:
            # "\ud800" alone is valid JSON but no text: as a name it would break printing and IRIs later.
            raise RecordingError(path, f"holds a string with a lone surrogate {err.object[err.start]!r} (expected "
                                       "Unicode text)") from None
    return data


def get(obj: Any, key: str | int, kind: type | tuple[type, ...], path: Path, where: str, field: str | None = None,
        *, optional: bool = False) -> Any:
    """``obj[key]`` checked to be of ``kind``; numbers must be finite. ``optional`` lets it be absent or null."""
    name = field or str(key)
    try:
        value = obj[key]
    except (KeyError, IndexError, TypeError):
        if optional:
            return None
        raise RecordingError(path, "is missing", where=where, field=name) from None
    if value is None and optional:
        return None
    kinds = kind if isinstance(kind, tuple) else (kind,)
    if float in kinds and isinstance(value, int) and not isinstance(value, bool):
        try:
            value = float(value)
        except OverflowError:
            raise RecordingError(path, f"is an integer of {len(str(value))} digits (expected a number)", where=where,
                                 field=name) from None
    if not isinstance(value, kinds) or (isinstance(value, bool) and bool not in kinds):
        expected = " or ".join(_TYPE_NAMES.get(k, k.__name__) for k in kinds)
        raise RecordingError(path, f"is {json.dumps(value)[:40]} (expected {expected})", where=where, field=name)
    if isinstance(value, float) and not math.isfinite(value):
        raise RecordingError(path, f"is {value} (expected a finite number)", where=where, field=name)
    return value
