"""Reading SPARQL 1.1 Protocol requests: the operation text and its dataset, by GET, form POST or direct POST.

Every part of a request is checked before it is used, and what is wrong is a 4xx naming the part:
the query string and form fields must be UTF-8 once percent-decoded (nothing is silently replaced),
a direct POST body is decoded in the ``charset`` its ``Content-Type`` declares (UTF-8 by default),
and the dataset's graphs (``default-graph-uri``, ``named-graph-uri``, ``using-graph-uri``,
``using-named-graph-uri``) must be IRIs.

Also the policy checks that need only the text: whether a query or update reaches out to the
network (``SERVICE``, ``LOAD``), which this server refuses unless started with ``--allow-service``.
pyoxigraph evaluates ``SERVICE`` with its own HTTP client and has no switch to turn it off, so the
keyword is looked for in the text, outside strings, IRIs and comments, where a SPARQL keyword can be
(:func:`code_only`).
"""

from __future__ import annotations

import codecs
import re
from dataclasses import dataclass
from http import HTTPStatus
from urllib.parse import parse_qsl

import pyoxigraph as ox
from starlette.requests import Request

from activitykg.kg.server.errors import EndpointError

FORM = "application/x-www-form-urlencoded"

# What cannot hold a keyword: string literals (long ones first), IRI references, comments.
_NOT_CODE = re.compile(r'"""(?:[^"\\]|\\.|"(?!""))*"""|\'\'\'(?:[^\'\\]|\\.|\'(?!\'\'))*\'\'\''
                       r'|"(?:[^"\\\n]|\\.)*"|\'(?:[^\'\\\n]|\\.)*\'|<[^<>"{}|^`\\\x00-\x20]*>|#[^\n]*')


@dataclass(frozen=True)
class Operation:
    """A query or update from a request, with the graphs its dataset names (none: the server's default)."""

    text: str | None
    default_graphs: tuple[str, ...] = ()
    named_graphs: tuple[str, ...] = ()


def media_type_of(request: Request) -> tuple[str, dict[str, str]]:
    """The request's ``Content-Type``: the media type (lower case) and its parameters (names in lower case)."""
    kind, *parameters = request.headers.get("content-type", "").split(";")
    params = {}
    for parameter in parameters:
        name, _, value = parameter.partition("=")
        params[name.strip().lower()] = value.strip().strip('"')
    return kind.strip().lower(), params


def _fields(text: str, where: str, encoding: str = "utf-8") -> list[tuple[str, str]]:
    """``name=value`` pairs of a query string or form body, percent-decoded strictly in ``encoding``."""
    try:
        return parse_qsl(text, keep_blank_values=True, encoding=encoding, errors="strict")
    except UnicodeDecodeError as err:
        raise EndpointError(f"the {where} is not {encoding} once percent-decoded (byte {err.object[err.start]:#04x}); "
                            f"percent-encode the {encoding} bytes of the text", HTTPStatus.BAD_REQUEST) from None


def query_fields(request: Request) -> list[tuple[str, str]]:
    """The parameters of the request's URL (Starlette's ``query_params`` would replace bytes that are not UTF-8)."""
    raw: bytes = request.scope.get("query_string", b"")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise EndpointError(f"the URL's query string holds a byte that is not UTF-8 ({raw[err.start]:#04x}); "
                            "percent-encode the UTF-8 bytes of the text", HTTPStatus.BAD_REQUEST) from None
    return _fields(text, "URL's query string")


def decoded(body: bytes, charset: str | None, what: str) -> str:
    """A body as text in its declared ``charset`` (UTF-8 when none is declared)."""
    encoding = charset or "utf-8"
    try:
        codecs.lookup(encoding)
    except LookupError:
        raise EndpointError(f"the {what} declares charset={encoding}, which this server does not know (send UTF-8)",
                            HTTPStatus.UNSUPPORTED_MEDIA_TYPE) from None
    try:
        return body.decode(encoding)
    except UnicodeDecodeError as err:
        declared = f"the declared charset={charset}" if charset else "UTF-8 (no charset was declared)"
        raise EndpointError(f"the {what} is not {declared}: byte {body[err.start]:#04x} at offset {err.start}",
                            HTTPStatus.BAD_REQUEST) from None


def checked_iris(fields: list[tuple[str, str]], name: str) -> tuple[str, ...]:
    """The values of parameter ``name``, each checked to be an IRI."""
    iris = []
    for field, value in fields:
        if field == name:
            try:
                iris.append(ox.NamedNode(value).value)
            except ValueError as err:
                raise EndpointError(f"{name}={value!r} is not an IRI ({err})", HTTPStatus.BAD_REQUEST) from None
    return tuple(iris)


async def read_operation(request: Request, kind: str) -> Operation:
    """The ``query`` or ``update`` of a request (``kind``), as the SPARQL 1.1 Protocol lets clients send it.

    GET carries it in the URL (queries only); POST as a form, or as the body with media type
    ``application/sparql-query`` / ``application/sparql-update`` and the dataset in the URL.
    """
    fields = query_fields(request)
    text: str | None = None
    if request.method == "POST":
        kind_of_body, params = media_type_of(request)
        body = await request.body()
        if kind_of_body == FORM:
            charset = params.get("charset")
            fields += _fields(decoded(body, charset, "form body"), "form body", charset or "utf-8")
        elif kind_of_body == f"application/sparql-{kind}":
            text = decoded(body, params.get("charset"), f"application/sparql-{kind} body")
        else:
            raise EndpointError(f"POST a {kind} as {FORM} (field {kind}=) or as application/sparql-{kind}; "
                                f"got {kind_of_body or 'no Content-Type'}", HTTPStatus.UNSUPPORTED_MEDIA_TYPE)
    given = [value for name, value in fields if name == kind]
    if text is None:
        if len(given) > 1:
            raise EndpointError(f"the request has {len(given)} '{kind}' parameters; give exactly one",
                                HTTPStatus.BAD_REQUEST)
        text = given[0] if given else None
    elif given:
        raise EndpointError(f"the request has a {kind} both in its body and in its URL; give one",
                            HTTPStatus.BAD_REQUEST)
    graph_field = "default-graph-uri" if kind == "query" else "using-graph-uri"
    named_field = "named-graph-uri" if kind == "query" else "using-named-graph-uri"
    return Operation(text, checked_iris(fields, graph_field), checked_iris(fields, named_field))


def code_only(sparql: str) -> str:
    """The SPARQL text with its strings, IRIs and comments blanked out (same length, so positions hold)."""
    return _NOT_CODE.sub(lambda match: " " * len(match.group()), sparql)


def mentions(sparql: str, keyword: str) -> bool:
    """True if ``keyword`` occurs in the SPARQL text as a keyword (not in a string, IRI, comment or name)."""
    return re.search(rf"(?<![\w:?$]){keyword}(?![\w:-])", code_only(sparql), re.IGNORECASE) is not None


def refuse_network_access(sparql: str) -> None:
    """A 403 :class:`EndpointError` if the operation would make the server fetch from the network."""
    for keyword, what in (("SERVICE", "SERVICE federation"), ("LOAD", "LOAD")):
        if mentions(sparql, keyword):
            raise EndpointError(f"{what} is turned off on this endpoint (it makes the server fetch from the network); "
                                "start it with --allow-service to allow it", HTTPStatus.FORBIDDEN)
