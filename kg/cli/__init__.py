"""The ``activitykg`` command line.

Each command lives in a module of its own under ``kg.cli``; this module assembles them and turns
every :class:`~grounding.errors.ActivityKGError` into one line on stderr and exit status 2.
"""

from __future__ import annotations

import sys

import typer

from grounding.errors import ActivityKGError
from kg.cli.common import NotBuiltYet, errors
from kg.cli.demo import demo
from kg.cli.info import info

app = typer.Typer(
    name="activitykg",
    help="Knowledge graphs of everyday human activities from RGB-D recordings.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
app.command()(info)
app.command()(demo)

#: Commands whose implementation has not landed yet, with the issue that brings each.
PENDING = {
    "ground": "grounding and knowledge-graph issues",
    "query": "knowledge-graph issue",
    "export": "publishing issue",
    "serve": "publishing issue",
    "ontology": "ontology issue",
    "evaluate": "knowledge-graph issue",
}


def _pending(command: str, what: str) -> None:
    @app.command(command, context_settings={"allow_extra_args": True, "ignore_unknown_options": True},
                 help=f"(not built yet: {what})")
    def placeholder() -> None:
        raise NotBuiltYet(command, what)


for _command, _what in PENDING.items():
    _pending(_command, _what)


def main(argv: list[str] | None = None) -> None:
    """Entry point of the console script: run the CLI, reporting user errors in one line.

    Usage errors are click's (exit 2); an :class:`ActivityKGError` from any command becomes
    ``activitykg: error: …`` on stderr and exit 2. Anything else is a bug and keeps its traceback.
    """
    try:
        app(args=argv, prog_name="activitykg")
    except ActivityKGError as err:
        errors.print(f"activitykg: error: {err}", markup=False, highlight=False, soft_wrap=True)
        sys.exit(2)
