"""``activitykg plot``: pictures of one recording, written to an image file.

``plot timeline RECORDING --out FILE.png`` builds the recording's knowledge graph
(:func:`activitykg.kg.pipeline.build`) and draws its interactions per hand — against the ground truth when
the recording has one — above the key fluents (:func:`activitykg.kg.plots.timeline`); ``plot trajectory
RECORDING --out FILE.png`` draws hands and objects from above and their height over time
(:func:`activitykg.grounding.plots.trajectories`). The image format follows the suffix (png, svg, pdf, …);
its size is ``--width`` × ``--height`` inches at ``--dpi``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from activitykg.errors import ConfigError
from activitykg.kg.cli.common import FormatOption, RateOption, console, load_recording
from activitykg.outputs import checked_output, written

plot_app = typer.Typer(name="plot", help="Pictures of a recording: timelines, trajectories.", no_args_is_help=True)

RecordingArgument = Annotated[Path, typer.Argument(help="Recording file or KIT take folder.")]
OutOption = Annotated[Path, typer.Option("--out", "-o", help="The image to write; its suffix gives the format.")]
EntitiesOption = Annotated[str | None, typer.Option(
    "--entities", help="Comma-separated entity ids, e.g. Person1.right_hand,cup (default: see the command).")]
WidthOption = Annotated[float, typer.Option("--width", min=1.0, max=100.0, help="Width in inches.")]
DpiOption = Annotated[int, typer.Option("--dpi", min=10, max=1200, help="Pixels per inch.")]


def names(text: str | None) -> list[str] | None:
    """``"a, b"`` → ``["a", "b"]``; None stays None."""
    return None if text is None else [t.strip() for t in text.split(",") if t.strip()]


def checked_out(out: Path) -> Path:
    """``out`` if matplotlib can write its suffix into an existing folder; :class:`ConfigError` otherwise."""
    from matplotlib.figure import Figure

    formats = Figure().canvas.get_supported_filetypes()
    suffix = out.suffix.lstrip(".").lower()
    if suffix not in formats:
        raise ConfigError(f"--out {out}: unknown image format {out.suffix!r} (expected one of "
                          f"{', '.join('.' + f for f in sorted(formats))})")
    return checked_output(out, "--out")


@plot_app.command("timeline")
def timeline_command(
    recording: RecordingArgument,
    out: OutOption,
    relations: Annotated[str | None, typer.Option(
        "--relations", help="Comma-separated fluent relations to show (default: the key fluents of the paper's "
                            "story, grounding.plots.KEY_RELATIONS: approaching, touching, holding, moving "
                            "together, above, over).")] = None,
    entities: EntitiesOption = None,
    mapping: Annotated[str | None, typer.Option(
        "--mapping", help="Name detections as a dataset's actions, as `activitykg evaluate` scores them: a "
                          "dataset (kit) or a TOML mapping file.")] = None,
    format: FormatOption = None,
    rate: RateOption = None,
    width: WidthOption = 12.0,
    height: Annotated[float | None, typer.Option(
        "--height", min=1.0, max=100.0, help="Height in inches (default: grows with the number of rows).")] = None,
    dpi: DpiOption = 100,
) -> None:
    """Interactions per hand (against the ground truth) above the fluents, on one time axis.

    Fluents are drawn between the hands and objects that take part in an interaction or a ground-truth segment, unless
    --entities says which.
    """
    # The pipeline's and matplotlib's imports are heavy; every other command (and --help) goes without them.
    from activitykg.grounding.plots import KEY_RELATIONS, relations_named
    from activitykg.kg.evaluate import load_mapping
    from activitykg.kg.pipeline import Settings, build, load_into
    from activitykg.kg.plots import interactions, timeline
    from activitykg.kg.store import GraphStore

    out = checked_out(out)
    chosen = names(relations) or list(KEY_RELATIONS)
    relations_named(chosen)  # a misspelt relation or mapping is reported before the recording is built
    vocabulary = None if mapping is None else load_mapping(mapping)
    rec = load_recording(recording, format, rate)
    built = build(rec, Settings(classifier="none"))  # interactions come from the rules; no inferred types are drawn
    store = GraphStore(None)
    load_into(store, built)
    found = interactions(store, built.recording)
    assert built.fluent_table is not None  # build() keeps the table; only a worker's summary goes without it
    figure = timeline(rec, built.fluent_table, found, relations=chosen, entities=names(entities), mapping=vocabulary,
                      size=(width, height))
    with written(out) as (partial,):
        figure.savefig(partial, dpi=dpi)
    console.print(f"wrote {out}: {len(found)} interactions of {rec.id}", soft_wrap=True)


@plot_app.command("trajectory")
def trajectory_command(
    recording: RecordingArgument,
    out: OutOption,
    entities: EntitiesOption = None,
    format: FormatOption = None,
    rate: RateOption = None,
    width: WidthOption = 12.0,
    height: Annotated[float, typer.Option("--height", min=1.0, max=100.0, help="Height in inches.")] = 5.0,
    dpi: DpiOption = 100,
) -> None:
    """Hands and objects seen from above, and their height over time (gaps where not observed).

    By default every hand (those of skeletons too) and every object.
    """
    from matplotlib.figure import Figure

    from activitykg.grounding.plots import trajectories

    out = checked_out(out)
    rec = load_recording(recording, format, rate)
    figure = trajectories(rec, names(entities), figure=Figure(figsize=(width, height), layout="constrained"))
    with written(out) as (partial,):
        figure.savefig(partial, dpi=dpi)
    console.print(f"wrote {out}: trajectories of {rec.id}", soft_wrap=True)


def register(app: typer.Typer) -> None:
    """Add ``activitykg plot`` (a command group) to the CLI."""
    app.add_typer(plot_app)
