"""Pictures of a recording's knowledge graph: its interactions on a timeline above the fluents that ground
them, scores against the ground truth, and query results as tables.

:func:`interactions` reads the interactions of one recording (their most specific task, agent,
hand, patient and time); :func:`interaction_lanes` makes timeline lanes of them, one per
effector, interleaved with the recording's ground truth for the same hand; :func:`timeline`
draws both panels — interactions (and truth) on top, the key fluents below — on one time axis.
The drawing itself is :func:`activitykg.grounding.plots.timeline`. :func:`class_scores` draws an
:class:`~activitykg.kg.evaluate.Evaluation` per class; :func:`table` shows a query's solutions in a notebook.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from html import escape

import numpy as np
import pyoxigraph as ox
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from activitykg.grounding.abstraction import abstract
from activitykg.grounding.fluents import FluentTable
from activitykg.grounding.plots import KEY_RELATIONS, NO_ACTOR, Lane, fluent_lanes, side_by_side, truth_lanes
from activitykg.grounding.plots import timeline as draw_timeline
from activitykg.grounding.recording import Kind, Recording
from activitykg.kg.evaluate import Evaluation, Mapping
from activitykg.kg.named_queries import library, readable
from activitykg.kg.store import Store, solutions
from activitykg.ontology.namespaces import TASKS

#: Interaction label of each task class (the first label :data:`activitykg.ontology.namespaces.TASKS` gives it).
LABELS: dict[str, str] = {str(task): label for label, task in reversed(TASKS.items())}


@dataclass(frozen=True)
class Interaction:
    """One derived interaction: its IRI, its most specific task class and that class's label
    (``pick_up``…), the names of its agent, hand and patient, and its time in seconds."""

    action: str
    task: str
    label: str
    agent: str | None
    effector: str | None
    patient: str | None
    begin: float
    end: float


def interactions(store: Store, recording: str) -> list[Interaction]:
    """The interactions of one recording (its id), in time order: the named query ``interactions``.

    The store must hold the ontology graph (for the most specific task), as :func:`activitykg.kg.pipeline.load_into`
    leaves it. A task class :data:`LABELS` does not know is labelled by its prefixed name.
    """
    query = library()["interactions"].text
    found: dict[str, Interaction] = {}
    for row in solutions(store, query, substitutions={"recording": ox.Literal(recording)}):
        task = row["task"].value
        found.setdefault(row["interaction"].value, Interaction(
            row["interaction"].value, task, LABELS.get(task) or readable(row["task"]), _value(row["agent"]),
            _value(row["effector"]), _value(row["patient"]), float(row["begin"].value), float(row["end"].value)))
    return list(found.values())


def _value(term: ox.Literal | None) -> str | None:
    return None if term is None else term.value


def interaction_lanes(found: Sequence[Interaction], recording: Recording | None = None,
                      mapping: Mapping | None = None) -> list[Lane]:
    """One lane per hand (or agent) of the interactions, keys their labels; with ``recording``, each
    hand's ground-truth lane (if it has one) just above its detected lane, for comparison.

    With a dataset's ``mapping`` (:func:`activitykg.kg.evaluate.load_mapping`) an interaction whose task the
    mapping scores is keyed by the dataset's action instead (``akg:Retreating`` → KIT's *retreat*),
    so that it has the colour of the truth it is scored against.
    """
    lanes: dict[str, Lane] = {}
    for who in dict.fromkeys(i.effector or i.agent or NO_ACTOR for i in found):
        mine = [i for i in found if (i.effector or i.agent or NO_ACTOR) == who]
        keys = tuple((mapping.action(i.task) if mapping else None) or i.label for i in mine)
        lanes[who] = Lane(f"{who} (detected)", np.array([i.begin for i in mine]), np.array([i.end for i in mine]),
                          keys)
    truth = {lane.label: replace(lane, label=f"{lane.label} (truth)") for lane in
             (truth_lanes(recording) if recording else [])}
    out = []
    for who in dict.fromkeys([*truth, *lanes]):
        out += [lane for lane in (truth.get(who), lanes.get(who)) if lane is not None]
    return out


def key_entities(recording: Recording, found: Sequence[Interaction]) -> list[str]:
    """The hands and objects that take part in an interaction or a ground-truth segment (every hand
    and object when there are none): whose fluents a timeline shows by default."""
    h = abstract(recording)
    candidates = [i for i, kind in zip(h.ids, h.kinds, strict=True) if kind in (Kind.HAND, Kind.OBJECT)]
    segments = recording.ground_truth.segments if recording.ground_truth else ()
    named = {n for i in found for n in (i.effector, i.patient)} | {
        n for s in segments for n in (s.actor, s.object, *s.roles.values())}
    return [i for i in candidates if i in named] or candidates


def timeline(recording: Recording, fluents: FluentTable, found: Sequence[Interaction], *,
             relations: Sequence[str] = KEY_RELATIONS, entities: Sequence[str] | None = None,
             mapping: Mapping | None = None, size: tuple[float, float | None] = (12.0, None)) -> Figure:
    """The interactions (against the ground truth per hand) above the fluents of ``relations`` between
    ``entities`` (default :func:`key_entities`), one time axis in seconds.

    ``mapping`` names interactions in a dataset's vocabulary (see :func:`interaction_lanes`); ``size``
    is ``(width, height)`` in inches, a height of None grows with the number of lanes.
    """
    top = interaction_lanes(found, recording, mapping)
    bottom = fluent_lanes(fluents, relations, key_entities(recording, found) if entities is None else entities)
    width, height = size
    # Each panel is as tall as its rows: a lane of overlapping interactions counts one row per sub-row.
    rows = max(sum(side_by_side(lane.starts, lane.ends)[1] for lane in top), 1), max(len(bottom), 1)
    figure = Figure(figsize=(width, height or 1.6 + 0.24 * sum(rows)), layout="constrained")
    upper, lower = figure.subplots(2, 1, sharex=True, height_ratios=rows)
    draw_timeline(top, upper, legend_title="interaction")
    upper.set_title(f"{recording.id}: interactions" + (" against the ground truth" if recording.ground_truth else ""))
    upper.set_xlabel("")
    draw_timeline(bottom, lower, legend_title="fluent")
    lower.set_title("fluents")
    lower.set_xlim(float(recording.times[0]), float(recording.times[-1]))
    return figure


def class_scores(evaluation: Evaluation, ax: Axes) -> Axes:
    """Frame-level precision, recall and F1 per action class (bars), and segment F1@50 (dots), on ``ax``."""
    names = [c.action for c in evaluation.classes]
    x = np.arange(len(names))
    for offset, measure, name in ((-0.27, "precision", "precision"), (0.0, "recall", "recall"), (0.27, "f1", "F1")):
        ax.bar(x + offset, [getattr(c, measure) for c in evaluation.classes], width=0.27, label=f"frame {name}")
    ax.plot(x, [c.segment_f1 for c in evaluation.classes], "kD", label="segment F1@50")
    ax.set_xticks(x, [f"{c.action}\n({c.support} frames)" for c in evaluation.classes], fontsize="small")
    ax.set(ylim=(0, 1.05), ylabel="score", title=f"{len(evaluation.recordings)} recording(s): macro F1 "
           f"{evaluation.macro_f1:.2f}, accuracy {evaluation.accuracy:.2f}, segment F1@50 {evaluation.segment_f1:.2f}")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False)
    ax.grid(axis="y", alpha=0.3)
    return ax


@dataclass(frozen=True)
class Table:
    """Rows of text under column names: an HTML table in a notebook, aligned columns when printed.

    ``total`` is the number of rows there were, of which ``rows`` are the first (see :func:`table`).
    """

    columns: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    total: int | None = None

    @property
    def caption(self) -> str:
        """``"12 rows"``, or ``"20 of 215 rows"`` when cut."""
        total = len(self.rows) if self.total is None else self.total
        shown = f"{len(self.rows)} of " if total > len(self.rows) else ""
        return f"{shown}{total} row{'' if total == 1 else 's'}"

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{escape(c)}</th>" for c in self.columns)
        body = "".join("<tr>" + "".join(f"<td>{escape(v)}</td>" for v in row) + "</tr>" for row in self.rows)
        return f"<table><caption>{self.caption}</caption><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"

    def __str__(self) -> str:
        widths = [max(len(x) for x in column) for column in zip(self.columns, *self.rows, strict=True)]
        lines = ("  ".join(x.ljust(w) for x, w in zip(line, widths, strict=True)).rstrip()
                 for line in (self.columns, *self.rows))
        return "\n".join([*lines, self.caption])


def table(solutions: ox.QuerySolutions, limit: int | None = None) -> Table:
    """The solutions of a SELECT query as a :class:`Table` (the first ``limit`` of them, if given),
    values as ``activitykg query`` shows them."""
    columns = tuple(v.value for v in solutions.variables)
    rows = [tuple(readable(row[c]) for c in columns) for row in solutions]
    return Table(columns, tuple(rows[:limit]), len(rows))
