"""Option values of the plain types without pydantic, which Typer (0.29) imports to coerce every value.

Typer builds a pydantic ``TypeAdapter`` for each parameter of the command it runs, even for a ``str``
or an ``int``; importing pydantic and building them took a fifth of a second of every start of the
CLI, more than a whole stage of a build. :func:`install` gives Typer a cheaper coercion for the
parameters the commands use most, ``str``, ``int``, ``float``, ``bool`` and ``Path`` (optional or
not, with ``min``/``max``): a value already of its type, or a plain number or path, is taken as
pydantic would take it (``tests/kg/cli/test_coercion.py`` holds the two together). Every other value
(``"1e3"`` for an ``int``, a number out of its range, a path that fails its checks) and every other
parameter type goes to Typer's own pydantic coercion, so that what it accepts and the error it reports
stay Typer's.

With a Typer whose coercion lies elsewhere (older ones use click's types, no pydantic) it does nothing.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

#: An ``int`` option's value as pydantic reads it without surprises: optional minus, decimal digits.
_INT = re.compile(r"-?[0-9]{1,18}")
#: A ``float`` option's value likewise: digits, a decimal point and digits after it.
_FLOAT = re.compile(r"-?[0-9]{1,18}(\.[0-9]{1,18})?")
_PLAIN = (str, int, float, bool)


try:  # a Typer with a runtime coercion per parameter, through pydantic
    from typer._coercion import RuntimeParam

    _ROUTABLE = True
except ImportError:  # an older Typer: click's types, nothing to route
    RuntimeParam = object  # type: ignore[assignment,misc]
    _ROUTABLE = False


@dataclass(frozen=True)
class PlainRuntimeParam(RuntimeParam):
    """The coercion of a plain parameter; what it cannot take goes to Typer's own (``original``)."""

    descriptor: Any = None
    original: Callable[[Any], Any] | None = None

    def _coerce_value(self, value: Any, param: Any, ctx: Any) -> Any:
        try:
            ok, result = _plain(self.annotation, self.parameter_info, value, param, ctx)
        except Exception:  # e.g. a path check's error: Typer's own coercion reports it, its way
            ok, result = False, None
        if ok:
            return result
        assert self.original is not None
        return self.original(self.descriptor)._coerce_value(value, param=param, ctx=ctx)


def install() -> bool:
    """Route Typer's coercion of plain parameters through :func:`runtime_param`; False if this Typer has none."""
    from typer import core

    original = getattr(core, "build_runtime_param", None)
    if original is None or not _ROUTABLE or getattr(original, "_activitykg", False):
        return False

    def build_runtime_param(descriptor: Any) -> Any:
        return runtime_param(descriptor, original)

    build_runtime_param._activitykg = True  # type: ignore[attr-defined]
    core.build_runtime_param = build_runtime_param
    return True


def runtime_param(descriptor: Any, original: Callable[[Any], Any]) -> Any:
    """Typer's runtime coercion of a parameter: the plain one if it applies, else ``original(descriptor)``."""
    info, annotation = descriptor.parameter_info, descriptor.annotation
    plain = (
        descriptor.file_annotation is None and info.parser is None and not info.clamp
        and isinstance(annotation, type) and not descriptor.is_choice
        and (annotation in _PLAIN or (descriptor.is_path and (info.path_type or annotation) is Path))
    )
    if not plain:
        return original(descriptor)
    return PlainRuntimeParam(parameter_info=info, annotation=annotation, descriptor=descriptor, original=original)


def _plain(annotation: type, info: Any, value: Any, param: Any, ctx: Any) -> tuple[bool, Any]:
    """``(True, value)`` coerced as pydantic would, or ``(False, None)`` when pydantic must say."""
    kind = type(value)
    if annotation is str or annotation is bool:
        return (kind is annotation, value)
    if annotation is int:
        if kind is str and _INT.fullmatch(value):
            value = int(value)
        elif kind is not int:
            return False, None
        return _in_range(value, info)
    if annotation is float:
        if (kind is str and _FLOAT.fullmatch(value)) or kind is int or kind is float:
            value = float(value)
        else:
            return False, None
        return _in_range(value, info)
    from typer._param_types import coerce_cli_path

    if kind is str and value and "\x00" not in value:
        value = Path(value)
    elif not isinstance(value, Path):
        return False, None
    return True, coerce_cli_path(value, info, path_type=Path, param=param, ctx=ctx)


def _in_range(value: float, info: Any) -> tuple[bool, Any]:
    low, high = info.min, info.max
    return ((low is None or value >= low) and (high is None or value <= high), value)
