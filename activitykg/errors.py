"""The one error type users see for bad input, and its base class.

Every reader, validator and configuration loader raises :class:`RecordingError` (or another
:class:`ActivityKGError`) with the file, the place in it and the field that is wrong, so that the
CLI can print a single actionable line and exit with status 2.
"""

from __future__ import annotations

import functools
from os import PathLike


class ActivityKGError(Exception):
    """Base of every error the project raises for a user's input or environment."""


class RecordingError(ActivityKGError, ValueError):
    """A recording (or its ground truth) is corrupt, truncated or inconsistent.

    The message reads ``FILE: WHERE: FIELD: what is wrong (expected ...)``, e.g.
    ``take_3/3d_objects/frame_12.json: object 2: bounding_box.x1: is smaller than x0``.
    """

    def __init__(
        self,
        path: str | PathLike[str] | None,
        problem: str,
        *,
        where: str | None = None,
        field: str | None = None,
    ) -> None:
        self.path = None if path is None else str(path)
        self.where = where
        self.field = field
        self.problem = problem
        parts = [p for p in (self.path, where, field) if p]
        super().__init__(": ".join([*parts, problem]))

    def __reduce__(self) -> tuple:
        # Worker processes send errors back pickled; rebuild from the parts, not from the message.
        return functools.partial(type(self), where=self.where, field=self.field), (self.path, self.problem)


def one_line(message: str) -> str:
    r"""A message as one line of text: line breaks and other control characters (which a parser's message
    may quote from the input) escaped, so that an error is always the one line users are promised.

    >>> one_line("Invalid IRI code point '\n' (line 2)")
    "Invalid IRI code point '\\n' (line 2)"
    """
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in message)


class ConfigError(ActivityKGError, ValueError):
    """A configuration value or file is invalid; the message names the key and what was expected."""
