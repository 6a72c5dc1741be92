"""Scoring detected interactions against a dataset's ground truth, hand by hand.

Every recording is built into its knowledge graph (:func:`activitykg.kg.pipeline.build`: ground, populate,
rules), its interactions are read back with SPARQL, and each hand's frames get a predicted label:

* an interaction's task class is scored as the dataset action that the mapping file says
  (``kg/mappings/<dataset>.toml``: data, not code); classes it does not list are not scored;
* **resolution**: where several scored interactions of one hand cover a frame, the one that began
  last wins — the hand's current activity is the one it started most recently (a stir that starts
  while the lift is still fading takes over) — and between two that began together, the shorter
  (the more specific); a frame no interaction covers gets the mapping's ``unassigned`` label
  (KIT: ``idle``).

Against the ground truth's label of the same hand and frame this gives **frame-level** precision,
recall and F1 per action class (frames of all hands and recordings pooled) and their macro
average over the classes the ground truth holds; and **segment-level** F1 at a temporal IoU of at
least 0.5 (Lea et al.'s F1@50 over maximal runs of one label: a predicted run is a hit when its
IoU with a not yet matched true run of the same label, the one it overlaps most, reaches 0.5).

**ROS bags** carry no ground truth of their own. A folder of bags is scored against a folder of
KIT-layout per-hand files (``take_N.json``) by **file-name order**: bag *i* (sorted by name) is
``take_i``, and the ground truth's frame numbers count the bag's frames, one per message holding
at least one body — how the shared OptiTrack KIT-layout takes were made from their bags
(:func:`bag_ground_truth`).
"""

from __future__ import annotations

import json
import multiprocessing
import re
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from activitykg.errors import ActivityKGError, ConfigError, RecordingError
from activitykg.grounding.config import GroundingConfig, read_toml
from activitykg.grounding.readers import kit, read
from activitykg.grounding.recording import Recording
from activitykg.kg.store import GraphStore, solutions
from activitykg.ontology.namespaces import AKG, DUL, RDF, RDFS, SOMA

#: Where the mapping files live (shipped inside the kg package).
MAPPINGS = Path(__file__).resolve().parent / "mappings"
#: The action vocabulary of each dataset a mapping file may name.
VOCABULARIES: dict[str, tuple[str, ...]] = {"kit": kit.ACTIONS}
#: Temporal IoU at which a predicted segment matches a true one.
SEGMENT_IOU = 0.5


@dataclass(frozen=True)
class Mapping:
    """Which dataset action each task class is scored as, and the label of uncovered frames."""

    dataset: str
    actions: dict[str, str]  # task class IRI -> action
    unassigned: str
    source: str

    def action(self, task_class: str) -> str | None:
        """The action a task class is scored as, or None when it is not scored."""
        return self.actions.get(task_class)


def load_mapping(name_or_path: str | Path) -> Mapping:
    """A mapping file: a dataset's name (``"kit"`` → ``kg/mappings/kit.toml``) or the path of a ``.toml`` file."""
    path = Path(name_or_path)
    if path.suffix != ".toml":
        path = MAPPINGS / f"{name_or_path}.toml"
        if not path.is_file():
            known = ", ".join(sorted(p.stem for p in MAPPINGS.glob("*.toml")))
            raise ConfigError(f"no mapping for dataset {name_or_path!r} (known: {known}; or give a .toml file)")
    data = read_toml(path, "a TOML mapping of task classes to actions")
    dataset = data.get("dataset")
    if dataset is None:
        raise ConfigError(f"{path}: dataset: missing (expected dataset = \"kit\", the dataset whose actions the file "
                          f"names; one of {', '.join(VOCABULARIES)})")
    if dataset not in VOCABULARIES:
        raise ConfigError(f"{path}: dataset: is {dataset!r} (expected one of {', '.join(VOCABULARIES)})")
    vocabulary = VOCABULARIES[dataset]

    def checked_action(key: str, value: object) -> str:
        if value is None:
            raise ConfigError(f"{path}: {key}: missing (expected a {dataset} action: {', '.join(vocabulary)})")
        if value not in vocabulary:
            raise ConfigError(f"{path}: {key}: is {value!r} (expected a {dataset} action: {', '.join(vocabulary)})")
        return str(value)

    actions = data.get("actions")
    if not isinstance(actions, dict) or not actions:
        raise ConfigError(f"{path}: actions: missing (expected a table of \"akg:TaskClass\" = \"action\")")
    classes: dict[str, str] = {}
    for key, value in actions.items():
        prefix, _, name = key.partition(":")
        try:
            if prefix != "akg":
                raise AttributeError(name)
            term: str = AKG[name]  # annotated, so that mypy does not read AKG[name] as a generic type
        except (AttributeError, KeyError):  # KeyError: rdflib's answer to names such as _NS
            raise ConfigError(f"{path}: actions.{key}: is not a task class of the ontology (expected akg:Name, "
                              "e.g. akg:Pouring)") from None
        classes[str(term)] = checked_action(f"actions.{key}", value)
    unassigned = checked_action("unassigned", data.get("unassigned"))
    return Mapping(dataset, classes, unassigned, str(path))


@dataclass(frozen=True)
class Detected:
    """One scored interaction of a hand: its action label and frames (inclusive)."""

    hand: str
    action: str
    start_frame: int
    end_frame: int


def detected(store: GraphStore, graph: str, mapping: Mapping) -> list[Detected]:
    """The interactions of one recording graph that the mapping scores, with their hand (its name) and frames."""
    rows = solutions(store, f"""
        SELECT ?class ?hand ?first ?last WHERE {{
          GRAPH <{graph}> {{
            ?action <{RDF.type}> <{DUL.Action}> ; <{DUL.executesTask}> ?task ;
                <{SOMA.involvesEffector}> ?effector ; <{AKG.occursIn}> ?interval .
            ?task <{RDF.type}> ?class .
            ?effector <{RDFS.label}> ?hand .
            ?interval <{AKG.startFrame}> ?first ; <{AKG.endFrame}> ?last .
          }}
        }}""")
    found = []
    for row in rows:
        action = mapping.action(row["class"].value)
        if action is not None:
            found.append(Detected(row["hand"].value, action, int(row["first"].value), int(row["last"].value)))
    return sorted(found, key=lambda d: (d.hand, d.start_frame, d.end_frame, d.action))


def predicted_labels(frames: np.ndarray, interactions: Iterable[Detected], unassigned: str) -> np.ndarray:
    """``(T,)`` the label of each frame number of one hand under the resolution rule (see the module docstring)."""
    labels = np.full(len(frames), unassigned, dtype=object)
    # Paint the winners last: earliest start first, and between equal starts the longer first.
    for d in sorted(interactions, key=lambda d: (d.start_frame, -(d.end_frame - d.start_frame))):
        labels[(frames >= d.start_frame) & (frames <= d.end_frame)] = d.action
    return labels


def true_labels(recording: Recording) -> dict[str, np.ndarray]:
    """Per hand of the ground truth, ``(T,)`` its label at each frame of the recording (``""`` where unlabelled)."""
    truth: dict[str, np.ndarray] = {}
    if recording.ground_truth is None:
        return truth
    for seg in recording.ground_truth.segments:
        if seg.actor is None:
            continue
        labels = truth.setdefault(seg.actor, np.full(recording.n_frames, "", dtype=object))
        labels[(recording.frames >= seg.start_frame) & (recording.frames <= seg.end_frame)] = seg.label
    return truth


@dataclass
class HandLabels:
    """True and predicted labels of one hand's frames (those the ground truth labels)."""

    recording: str
    hand: str
    truth: list[str]
    predicted: list[str]


@dataclass
class Take:
    """What one recording contributes: its hands' labels, and the seconds its steps took."""

    recording: str
    hands: list[HandLabels]
    interactions: int
    seconds: dict[str, float] = field(default_factory=dict)


def evaluate_recording(recording: Recording, mapping: Mapping, grounding: GroundingConfig | None = None) -> Take:
    """Build one recording's knowledge graph (no reasoner; the knowledge graph's grounding unless ``grounding``
    says otherwise) and label its hands' frames."""
    from activitykg.kg.pipeline import Settings, build

    if recording.ground_truth is None or not recording.ground_truth.segments:
        raise ActivityKGError(f"{recording.source.path or recording.id}: has no ground truth to evaluate against")
    built = build(recording, Settings(classifier="none") if grounding is None else
                  Settings(grounding=grounding, classifier="none"))
    store = GraphStore(None)
    store.replace_graphs(built.graphs[:1])
    found = detected(store, built.graph, mapping)
    hands = []
    for hand, truth in true_labels(recording).items():
        predicted = predicted_labels(recording.frames, [d for d in found if d.hand == hand], mapping.unassigned)
        labelled = truth != ""
        hands.append(HandLabels(recording.id, hand, truth[labelled].tolist(), predicted[labelled].tolist()))
    return Take(recording.id, hands, len(found), dict(built.seconds))


def evaluate_file(path: Path, format: str | None, options: dict[str, object], mapping: Mapping,
                  grounding: GroundingConfig | None = None) -> Take:
    """Read one recording and :func:`evaluate_recording` it (the unit of work of a worker process)."""
    return evaluate_recording(read(path, format, **options), mapping, grounding)


def bag_ground_truth(bags: Sequence[Path], folder: Path) -> dict[Path, Path]:
    """Each bag's ground-truth file: bag *i* in file-name order is ``take_i.json`` below ``folder``.

    The folder must hold exactly one ``take_N.json`` for each N = 0 … len(bags) − 1 (the takes of
    one subject and task): anything else would pair a bag with another take's actions.
    """
    takes: dict[int, Path] = {}
    for file in sorted(Path(folder).rglob("take_*.json")):
        match = re.fullmatch(r"take_(\d+)\.json", file.name)
        if match is None:
            continue
        number = int(match.group(1))
        if number in takes:
            raise RecordingError(folder, f"holds take_{number}.json twice ({takes[number]} and {file}): give the "
                                         "ground-truth folder of one subject and task")
        takes[number] = file
    ordered = sorted(bags, key=lambda p: p.name)
    if sorted(takes) != list(range(len(ordered))):
        raise RecordingError(folder, f"holds ground truth for takes {sorted(takes) or 'none'} (expected take_0 … "
                                     f"take_{len(ordered) - 1}.json: bag i in file-name order is take_i, one per "
                                     f"bag, and there are {len(ordered)} bags)", field="--ground-truth")
    return {bag: takes[i] for i, bag in enumerate(ordered)}


@dataclass(frozen=True)
class Skipped:
    """A recording that could not be scored (a faulty ground-truth file, an unreadable frame): what is wrong."""

    path: str
    reason: str


def evaluate_files(paths: Sequence[Path], format: str | None, options: dict[str, object], mapping: Mapping, *,
                   workers: int, progress: Callable[[Take | Skipped], None] | None = None,
                   per_path: dict[Path, dict[str, object]] | None = None,
                   grounding: GroundingConfig | None = None) -> tuple[list[Take], list[Skipped]]:
    """Evaluate recordings in ``workers`` processes: the takes scored and those skipped, each in the order of ``paths``.

    ``per_path`` adds reader options of single recordings (a bag's ``ground_truth`` file), ``grounding``
    replaces the knowledge graph's grounding configuration (see :func:`evaluate_recording`). A recording
    whose reading or building fails with an :class:`ActivityKGError` is skipped with the error's one
    line as its reason; the others are still scored.
    """
    done: dict[Path, Take | Skipped] = {}
    each = {path: {**options, **(per_path or {}).get(path, {})} for path in paths}

    def finish(path: Path, outcome: Take | Skipped) -> None:
        done[path] = outcome
        if progress:
            progress(outcome)

    if workers <= 1 or len(paths) <= 1:
        for path in paths:
            try:
                finish(path, evaluate_file(path, format, each[path], mapping, grounding))
            except ActivityKGError as err:
                finish(path, Skipped(str(path), str(err)))
    else:
        # A fresh interpreter per worker (spawn): nothing of the parent's state is shared by accident.
        context = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=min(workers, len(paths)), mp_context=context) as pool:
            futures = {pool.submit(evaluate_file, path, format, each[path], mapping, grounding): path for path in paths}
            for future in as_completed(futures):
                try:
                    finish(futures[future], future.result())
                except ActivityKGError as err:
                    finish(futures[future], Skipped(str(futures[future]), str(err)))
    outcomes = [done[path] for path in paths]
    return [t for t in outcomes if isinstance(t, Take)], [t for t in outcomes if isinstance(t, Skipped)]


# -- scores --------------------------------------------------------------------------------------------

@dataclass
class ClassScore:
    """Frame- and segment-level scores of one action class."""

    action: str
    support: int          # true frames
    predicted: int        # predicted frames
    precision: float
    recall: float
    f1: float
    segments: int         # true segments
    segment_hits: int     # predicted segments matching a true one at IoU >= SEGMENT_IOU
    predicted_segments: int
    segment_f1: float


@dataclass
class Evaluation:
    """Scores over every hand of every recording, per class and overall."""

    mapping: str
    recordings: list[str]
    frames: int
    classes: list[ClassScore]
    macro_f1: float          # frame-level, over the classes the ground truth holds
    accuracy: float          # frame-level
    segment_f1: float        # F1@50 over all classes
    seconds: dict[str, float] = field(default_factory=dict)
    skipped: list[Skipped] = field(default_factory=list)

    def to_json(self) -> str:
        """The evaluation as JSON (what ``--out FILE`` writes)."""
        return json.dumps(asdict(self), indent=2)


def _f1(precision: float, recall: float) -> float:
    return 2 * precision * recall / (precision + recall) if precision + recall else 0.0


def runs(labels: Sequence[str]) -> list[tuple[str, int, int]]:
    """Maximal runs of one label: ``(label, first, last)`` positions, inclusive."""
    out: list[tuple[str, int, int]] = []
    for i, label in enumerate(labels):
        if out and out[-1][0] == label and out[-1][2] == i - 1:
            out[-1] = (label, out[-1][1], i)
        else:
            out.append((label, i, i))
    return out


def segment_hits(truth: Sequence[str], predicted: Sequence[str], iou: float = SEGMENT_IOU) -> dict[str, int]:
    """Per label, how many predicted runs match a true run of that label (each true run matched once)."""
    true_runs = runs(truth)
    used = [False] * len(true_runs)
    hits: dict[str, int] = {}
    for label, first, last in runs(predicted):
        best, best_iou = -1, 0.0
        for k, (true_label, t_first, t_last) in enumerate(true_runs):
            if true_label != label or t_last < first or t_first > last:
                continue
            overlap = min(last, t_last) - max(first, t_first) + 1
            value = overlap / (max(last, t_last) - min(first, t_first) + 1)
            if value > best_iou:
                best, best_iou = k, value
        if best >= 0 and best_iou >= iou and not used[best]:
            used[best] = True
            hits[label] = hits.get(label, 0) + 1
    return hits


def score(takes: Sequence[Take], mapping: Mapping, skipped: Sequence[Skipped] = ()) -> Evaluation:
    """Frame-level and segment-level scores of the takes' hands (``skipped``: the recordings left out, and why)."""
    hands = [h for take in takes for h in take.hands]
    truth = np.array([x for h in hands for x in h.truth], dtype=object)
    predicted = np.array([x for h in hands for x in h.predicted], dtype=object)
    true_segments: dict[str, int] = {}
    predicted_segments: dict[str, int] = {}
    hits: dict[str, int] = {}
    for h in hands:
        for source, counts in ((h.truth, true_segments), (h.predicted, predicted_segments)):
            for label, _, _ in runs(source):
                counts[label] = counts.get(label, 0) + 1
        for label, n in segment_hits(h.truth, h.predicted).items():
            hits[label] = hits.get(label, 0) + n
    seen = set(truth) | set(predicted)
    vocabulary = VOCABULARIES[mapping.dataset]
    order = [a for a in vocabulary if a in seen] + sorted(seen - set(vocabulary))
    classes = []
    for action in order:
        tp = int(np.sum((truth == action) & (predicted == action)))
        support, guessed = int(np.sum(truth == action)), int(np.sum(predicted == action))
        precision = tp / guessed if guessed else 0.0
        recall = tp / support if support else 0.0
        n_true, n_pred, n_hit = true_segments.get(action, 0), predicted_segments.get(action, 0), hits.get(action, 0)
        seg_f1 = 2 * n_hit / (n_true + n_pred) if n_true + n_pred else 0.0
        classes.append(ClassScore(action, support, guessed, precision, recall, _f1(precision, recall), n_true,
                                  n_hit, n_pred, seg_f1))
    in_truth = [c for c in classes if c.support]
    all_true, all_pred = sum(true_segments.values()), sum(predicted_segments.values())
    seconds: dict[str, float] = {}
    for take in takes:
        for step, value in take.seconds.items():
            seconds[step] = seconds.get(step, 0.0) + value
    return Evaluation(
        mapping.source, [t.recording for t in takes], len(truth), classes,
        float(np.mean([c.f1 for c in in_truth])) if in_truth else 0.0,
        float(np.mean(truth == predicted)) if len(truth) else 0.0,
        2 * sum(hits.values()) / (all_true + all_pred) if all_true + all_pred else 0.0,
        seconds, list(skipped))
