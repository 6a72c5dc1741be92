"""The ``activitykg`` command line.

Each command lives in a module of its own under ``activitykg.kg.cli``; this module assembles them and turns
every :class:`~activitykg.errors.ActivityKGError` into one line on stderr and exit status 2.
"""

from __future__ import annotations

import gc
import sys
from typing import Any

import typer

from activitykg.errors import ActivityKGError, one_line
from activitykg.kg.cli import (
    build,
    constraints,
    demo,
    evaluate,
    explain,
    export,
    ground,
    info,
    ontology,
    plot,
    query,
    serve,
)
from activitykg.kg.cli.coercion import install as install_coercion
from activitykg.kg.cli.common import errors

install_coercion()  # plain option values without importing pydantic

#: How the app is made (the whole one, and the one of a single command that :func:`main` runs).
_APP = {"name": "activitykg", "help": "Knowledge graphs of everyday human activities from RGB-D recordings.",
        "no_args_is_help": True, "add_completion": False, "pretty_exceptions_enable": False}

app = typer.Typer(**_APP)  # type: ignore[arg-type]

#: One module per command, in the order ``--help`` lists them; each has ``register(app)``.
COMMANDS = (info, demo, ground, build, query, explain, evaluate, constraints, ontology, export, serve, plot)
for _module in COMMANDS:
    _module.register(app)


def _app_for(args: list[str]) -> typer.Typer:
    """The app that runs ``args``: when they start with the name of a command (not of a group of them), an app
    of that command alone, which parses and runs them as the whole app does; else the whole app.

    Typer makes the click form of every command of an app before it parses anything, from their
    signatures; for the one command a process runs that took a tenth of the time.
    """
    for module in COMMANDS if args else ():
        alone = typer.Typer(**_APP)  # type: ignore[arg-type]
        module.register(alone)
        names = [info.name or typer.main.get_command_name(info.callback.__name__)
                 for info in alone.registered_commands if info.callback is not None]
        if alone.registered_groups or names != [args[0]]:
            continue
        alone.callback()(_group)  # a group still: `activitykg NAME …`, its usage lines and errors as before
        return alone
    return app


def _group() -> None:
    """The group of the single command an app of :func:`_app_for` holds: no options of its own, as the whole app."""


__all__ = ["app", "command", "main"]


def __getattr__(name: str) -> Any:
    """``command``: the click command behind the Typer app (what ``docs/cli.md`` generates the reference from),
    built when first asked for: :func:`main` builds its own, and building it takes a good part of a start-up."""
    if name == "command":
        globals()["command"] = built = typer.main.get_command(app)
        return built
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def main(argv: list[str] | None = None) -> None:
    """Entry point of the console script: run the CLI, reporting user errors in one line.

    Usage errors are click's (exit 2); an :class:`ActivityKGError` from any command becomes
    ``activitykg: error: …`` on stderr and exit 2. Anything else is a bug and keeps its traceback.

    Without ``argv`` this is the process's own command line, which ends when the command does: the objects
    left are then frozen (:func:`gc.freeze`), so that the interpreter's exit does not search them for
    reference cycles to free memory the process is about to give back (a tenth of a second after a build;
    every file and store the command opened is closed by then, and ``atexit`` handlers still run).
    """
    try:
        _app_for(sys.argv[1:] if argv is None else argv)(args=argv, prog_name="activitykg")
    except ActivityKGError as err:
        errors.print(f"activitykg: error: {one_line(str(err))}", markup=False, highlight=False, soft_wrap=True)
        sys.exit(2)
    finally:
        if argv is None:
            gc.freeze()
