"""Interactions against a generated scene's ground truth, one by one: each found once, with its participants, in time.

:func:`mismatches` is the criterion of the generated scene's tests and of its noise sweep
(``benchmarks/bench_scene_sweep.py``): for every ground-truth segment exactly one derived
interaction of its task class, hand and patient, beginning and ending within ``tolerance`` seconds
of the segment and with the same roles (recipient, destination, object passed over) — and no other
interaction of the scored classes. A ``passing_over`` segment without an object passed over is a
plain pass (``akg:Passing``). Each mismatch is one line saying what went wrong.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from activitykg.grounding.recording import Recording, Segment
from activitykg.kg.store import GraphStore, solutions
from activitykg.ontology.namespaces import AKG, DUL, RDF, RDFS, SOMA, TASKS

#: "within 0.2 s", allowing for the rounding of frame times (six frames at 30 Hz).
TOLERANCE = 0.2 + 1e-6
#: The roles a segment may name, and the property that gives each.
ROLES = {"recipient": AKG.hasRecipient, "destination": AKG.hasDestination, "over": AKG.hasObjectPassedOver}


@dataclass(frozen=True)
class Found:
    """An interaction read back from a recording's graph."""

    task: str                # the most specific task class
    hand: str
    patient: str
    begin: float
    end: float
    roles: frozenset[tuple[str, str]]
    label: str


def found_interactions(store: GraphStore, graph: str) -> list[Found]:
    """Every interaction of one recording graph, with its effector, patient, time, roles and label."""
    found = []
    for row in solutions(store, f"""
            SELECT ?action ?hand ?patient ?begin ?end ?label (GROUP_CONCAT(STR(?class)) AS ?classes) WHERE {{
              GRAPH <{graph}> {{
                ?action a <{DUL.Action}> ; <{DUL.executesTask}>/<{RDF.type}> ?class ; <{RDFS.label}> ?label ;
                    <{SOMA.involvesEffector}>/<{RDFS.label}> ?hand ; <{AKG.hasPatient}>/<{RDFS.label}> ?patient ;
                    <{AKG.occursIn}> [ <{SOMA.hasIntervalBegin}> ?begin ; <{SOMA.hasIntervalEnd}> ?end ] .
              }}
            }} GROUP BY ?action ?hand ?patient ?begin ?end ?label"""):
        classes = set(row["classes"].value.split())
        task = str(AKG.PassingOver) if str(AKG.PassingOver) in classes else \
            sorted(classes & {str(t) for t in TASKS.values()})[0]
        roles = frozenset((role, r["name"].value) for role, prop in ROLES.items() for r in solutions(store,
            f"SELECT ?name WHERE {{ GRAPH <{graph}> {{ <{row['action'].value}> <{prop}>/<{RDFS.label}> ?name }} }}"))
        found.append(Found(task, row["hand"].value, row["patient"].value, float(row["begin"].value),
                           float(row["end"].value), roles, row["label"].value))
    return found


def expected_task(segment: Segment) -> str:
    """The task class a segment is found as (a passing-over with nothing passed over is a pass)."""
    if segment.label == "passing_over" and "over" not in segment.roles:
        return str(AKG.Passing)
    return str(TASKS[segment.label])


def mismatches(recording: Recording, found: Iterable[Found], labels: Iterable[str],
               tolerance: float = TOLERANCE) -> list[str]:
    """What does not match between the recording's ground-truth segments and the interactions found (none: all do).

    ``labels`` are the interaction labels scored (``reach_for``, ``pick_up``, …): an interaction of
    one of their classes that matches no segment is a mismatch too.
    """
    found = list(found)
    rate = recording.source.rate or 1.0
    problems: list[str] = []
    matched: set[Found] = set()
    for seg in recording.ground_truth.segments if recording.ground_truth else ():
        task = expected_task(seg)
        candidates = [f for f in found if f.task == task and f.hand == seg.actor and f.patient == seg.object]
        begin, end = seg.start_frame / rate, seg.end_frame / rate
        what = f"{seg.label} of {seg.actor} ({begin:.2f}–{end:.2f} s)"
        matched.update(candidates)
        if len(candidates) != 1:
            problems.append(f"{what}: found {len(candidates)} " +
                            " ".join(f"[{f.begin:.2f}–{f.end:.2f}]" for f in candidates))
            continue
        (f,) = candidates
        if abs(f.begin - begin) > tolerance or abs(f.end - end) > tolerance:
            problems.append(f"{what}: found at {f.begin:.2f}–{f.end:.2f} s")
        if f.roles != frozenset(seg.roles.items()):
            problems.append(f"{what}: roles {dict(f.roles)} (expected {dict(seg.roles)})")
    scored = {str(TASKS[label]) for label in labels} | {str(AKG.Passing)}
    problems += [f"not in the ground truth: {f.label} ({f.begin:.2f}–{f.end:.2f} s)"
                 for f in found if f.task in scored and f not in matched]
    return problems
