"""The request-body limit (``--max-request-mb``): a 413 before the body is read, as ASGI middleware.

A request whose ``Content-Length`` is over the limit is answered 413 at once, before the application
runs and before any of its body is received; one without a length (chunked) is counted as it is
received and answered 413 as soon as it passes the limit. Either way the server holds at most the
limit of any body in memory, where without it a large POST was read whole before being answered
(``docs/benchmarks/index.md``, ``serve``).
"""

from __future__ import annotations

from http import HTTPStatus

from starlette.responses import PlainTextResponse
from starlette.types import ASGIApp, Message, Receive, Scope, Send


class _TooLarge(Exception):
    """The body passed the limit while it was being received."""


class BodyLimit:
    """ASGI middleware refusing request bodies over ``limit`` bytes with 413."""

    def __init__(self, app: ASGIApp, limit: int) -> None:
        self.app, self.limit = app, limit

    def refusal(self, length: int | None) -> PlainTextResponse:
        """The 413 answer (``length``: the declared body size, when there is one)."""
        size = "" if length is None else f" ({length / 2**20:.1f} MB)"
        return PlainTextResponse(f"the request body{size} is larger than this server's limit of "
                                 f"{self.limit / 2**20:g} MB (--max-request-mb)\n",
                                 status_code=HTTPStatus.REQUEST_ENTITY_TOO_LARGE, headers={"Connection": "close"})

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = _content_length(scope)
        if declared is not None and declared > self.limit:
            await self.refusal(declared)(scope, receive, send)
            return
        received = 0
        started = False

        async def counted_receive() -> Message:
            nonlocal received
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > self.limit:
                    raise _TooLarge
            return message

        async def watched_send(message: Message) -> None:
            nonlocal started
            started = started or message["type"] == "http.response.start"
            await send(message)

        try:
            await self.app(scope, counted_receive, watched_send)
        except _TooLarge:
            if started:
                raise
            await self.refusal(None)(scope, receive, send)


def _content_length(scope: Scope) -> int | None:
    for name, value in scope.get("headers", []):
        if name == b"content-length":
            try:
                return int(value)
            except ValueError:
                return None
    return None
