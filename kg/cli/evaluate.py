"""``activitykg evaluate DATASET_DIR --format kit``: score detected interactions against a dataset's ground truth.

Every recording below the folder is built into its knowledge graph (in worker processes), its
interactions are mapped to the dataset's actions by ``kg/mappings/<format>.toml`` (or
``--mapping FILE``) and scored per hand, frame by frame and segment by segment
(:mod:`activitykg.kg.evaluate`); ``--config FILE`` sets grounding thresholds over the knowledge
graph's defaults (to score a tuning). Prints a table per action class and writes the whole evaluation as JSON
with ``--out FILE``.

A folder of ROS bags (``--format rosbag``) is scored against ``--ground-truth DIR``, a folder of
KIT-layout ``take_N.json`` files: bag *i* in file-name order is ``take_i`` (the mapping is then
``kit``'s unless ``--mapping`` says otherwise); ``--bodies`` describes the bags' bodies.

A recording that cannot be scored (its ground truth names objects the recording lacks, its
boundaries go backwards, a frame is unreadable) is reported on stderr in one line and left out;
the others are still scored. Exit status: 0 when every recording was scored, 1 when some were
skipped (the scores are over the rest), 2 when nothing could be scored or the input is wrong.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from activitykg.errors import ConfigError, RecordingError
from activitykg.grounding.readers import discover
from activitykg.kg.cli.common import (
    BodiesOption,
    ConfigOption,
    RateOption,
    UnitsOption,
    console,
    errors,
    reader_options,
    show_table,
)
from activitykg.outputs import checked_output, written

if TYPE_CHECKING:
    from activitykg.kg.evaluate import Evaluation


def table(evaluation: Evaluation) -> Table:
    """Per action class: frames, frame-level precision / recall / F1, segments and their F1 at IoU 0.5."""
    out = Table(show_edge=False, header_style="bold")
    for column in ("action", "frames", "predicted", "precision", "recall", "F1", "segments", "F1@50"):
        out.add_column(column, justify="left" if column == "action" else "right")
    for c in evaluation.classes:
        out.add_row(c.action, str(c.support), str(c.predicted), f"{c.precision:.2f}", f"{c.recall:.2f}",
                    f"{c.f1:.2f}", f"{c.segment_hits}/{c.segments}", f"{c.segment_f1:.2f}")
    return out


def evaluate_command(
    dataset: Annotated[Path, typer.Argument(help="A folder of recordings with ground truth (e.g. KIT takes).")],
    format: Annotated[str, typer.Option("--format", "-f", help="Recording format of the dataset (kit, rosbag).")],
    mapping: Annotated[Path | None, typer.Option(
        "--mapping", help="TOML mapping of task classes to the dataset's actions (default: kg/mappings/FORMAT.toml).")
    ] = None,
    workers: Annotated[int, typer.Option(
        "--workers", min=1, help="Worker processes (default: the number of cores).")] = os.cpu_count() or 1,
    out: Annotated[Path | None, typer.Option("--out", help="Write the evaluation as JSON here.")] = None,
    rate: RateOption = None,
    bodies: BodiesOption = None,
    ground_truth: Annotated[Path | None, typer.Option(
        "--ground-truth", help="Folder of KIT-layout take_N.json files for a folder of ROS bags: bag i in "
        "file-name order is take_i.")] = None,
    units: UnitsOption = None,
    config_file: ConfigOption = None,
) -> None:
    """Score the interactions found in every recording against its ground truth, per hand."""
    from activitykg.grounding import config as grounding_config
    from activitykg.kg.evaluate import (  # the pipeline: heavy
        Skipped,
        Take,
        bag_ground_truth,
        evaluate_files,
        load_mapping,
        score,
    )
    from activitykg.kg.pipeline import KG_GROUNDING

    grounding = grounding_config.load(config_file, KG_GROUNDING) if config_file is not None else None
    if out is not None:
        checked_output(out, "--out")
    chosen = load_mapping(mapping if mapping is not None else ("kit" if format == "rosbag" else format))
    paths = discover(dataset, format)
    if not paths:
        raise RecordingError(dataset, f"holds no {format} recordings")
    options = reader_options(rate, bodies, units)
    per_path: dict[Path, dict[str, object]] = {}
    if ground_truth is not None:
        if format != "rosbag":
            raise ConfigError("--ground-truth: is for a folder of ROS bags (--format rosbag); other formats find "
                              "their own ground truth")
        per_path = {bag: {"ground_truth": file} for bag, file in bag_ground_truth(paths, ground_truth).items()}
    elif format == "rosbag":
        raise ConfigError("--ground-truth: missing (ROS bags hold no ground truth: give the folder of take_N.json "
                          "files made from them, bag i in file-name order being take_i)")

    def advance(outcome: Take | Skipped) -> None:
        if isinstance(outcome, Skipped):
            errors.print(f"activitykg: skipped: {outcome.reason}", soft_wrap=True, markup=False, highlight=False)
        bar.update(task, advance=1, description=outcome.recording if isinstance(outcome, Take) else "")

    with Progress(TextColumn("evaluating"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.description}"),
                  TimeElapsedColumn(), console=errors, transient=True) as bar:
        task = bar.add_task("", total=len(paths))
        takes, skipped = evaluate_files(paths, format, options, chosen, workers=workers, per_path=per_path,
                                        progress=advance, grounding=grounding)
    if not takes:
        raise RecordingError(dataset, f"none of its {len(paths)} recording(s) could be scored (see above)")
    evaluation = score(takes, chosen, skipped)
    left_out = f", {len(skipped)} skipped" if skipped else ""
    console.print(f"[bold]{len(takes)} recordings[/bold]{left_out}, {evaluation.frames} hand-frames, "
                  f"mapping {chosen.source}", soft_wrap=True)
    show_table(table(evaluation))
    console.print(f"frame-level macro-F1 {evaluation.macro_f1:.3f} (over the classes of the ground truth), "
                  f"accuracy {evaluation.accuracy:.3f}; segment F1@50 {evaluation.segment_f1:.3f}")
    if out is not None:
        with written(out) as (partial,):
            partial.write_text(evaluation.to_json(), encoding="utf-8")
        console.print(f"→ {out}", soft_wrap=True)
    if skipped:
        raise typer.Exit(code=1)


def register(app: typer.Typer) -> None:
    """Add ``activitykg evaluate`` to the CLI."""
    app.command("evaluate")(evaluate_command)
