"""The endpoint's error: a message and the HTTP status it is answered with (as one line of text).

One class with the status as data (``http.HTTPStatus``): 400 malformed request or query, 401 a write
without a valid bearer token, 403 what this server is not configured to do, 404, 405 a method the
path does not take (with ``Allow``), 406 no acceptable media type, 413 a request body over
``--max-request-mb``, 415 an unreadable body, 422 a result over ``--max-result-mb``, 503 past
``--timeout`` or every worker busy. ``headers`` go with the answer (``Allow``, ``Retry-After``).
Errors cross from worker processes pickled, which keeps every argument.
"""

from __future__ import annotations

from collections.abc import Mapping
from http import HTTPStatus

from activitykg.errors import ActivityKGError


class EndpointError(ActivityKGError):
    """A request the endpoint answers with ``status``, this message and ``headers``."""

    def __init__(self, message: str, status: HTTPStatus = HTTPStatus.INTERNAL_SERVER_ERROR,
                 headers: Mapping[str, str] | None = None) -> None:
        super().__init__(message, status, dict(headers or {}))
        self.status = HTTPStatus(status)
        self.headers = dict(headers or {})

    def __str__(self) -> str:
        return str(self.args[0])
