"""Fluents: per-frame relation codes become maximal intervals (``holds-in``), held in one columnar table.

A relation that holds over consecutive frames holds *in* the interval they span. Flicker from
sensor noise is suppressed in two steps: the relation calculi threshold their measures with
hysteresis (:func:`activitykg.grounding.signals.quantise`), and :func:`debounce` absorbs every run of a code
shorter than ``min_duration`` seconds into the run before it (the one after it at the start), so a
relation holds at least that long once it holds at all. Short gaps of *unknown* (a tracker that
lost an object for a frame or two) are bridged the same way.

:class:`FluentTable` has the columns ``relation, subject, object, start_frame, end_frame,
start_time, end_time`` (end inclusive; ``object`` is ``""`` for one-place relations such as
``motion:moving``), dictionary-encoded as numpy arrays, and writes CSV or Parquet.
:meth:`FluentTable.holds_at` answers ``holds-at(φ, t)`` from the intervals.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from activitykg.errors import ActivityKGError, ConfigError, RecordingError
from activitykg.families import UNKNOWN, Family
from activitykg.grounding.signals import frame_period

COLUMNS = ("relation", "subject", "object", "start_frame", "end_frame", "start_time", "end_time")


@dataclass(frozen=True, eq=False)
class Runs:
    """Maximal runs of equal codes in ``(T, P)`` codes, pair by pair (pair-major order).

    ``pair``, ``code``, ``first``, ``last`` (frame positions, inclusive) and ``group`` (runs in the
    same pair and the same segment of the ``within`` labels share a group) are ``(R,)`` arrays.
    """

    pair: np.ndarray
    code: np.ndarray
    first: np.ndarray
    last: np.ndarray
    group: np.ndarray

    @staticmethod
    def of(codes: np.ndarray, within: np.ndarray | None = None) -> Runs:
        """The runs of ``codes`` ``(T, P)``; a change of ``within`` ``(T, P)`` labels also ends a run."""
        n_frames = codes.shape[0]
        flat = codes.T.reshape(-1)
        starts = np.ones(flat.shape, dtype=bool)
        np.not_equal(flat[1:], flat[:-1], out=starts[1:])
        starts[::n_frames] = True
        segment = None
        if within is not None:
            labels = within.T.reshape(-1)
            segment = np.zeros(flat.shape, dtype=bool)
            np.not_equal(labels[1:], labels[:-1], out=segment[1:])
            segment[::n_frames] = True
            starts |= segment
        first = np.flatnonzero(starts)
        last = np.append(first[1:], flat.size) - 1
        pair = first // n_frames
        group = pair if segment is None else (np.cumsum(segment) - 1)[first]
        return Runs(pair, flat[first], first - pair * n_frames, last - pair * n_frames, group)


def debounce(codes: np.ndarray, times: np.ndarray, min_duration: float, within: np.ndarray | None = None
             ) -> np.ndarray:
    """``(T, P)`` codes with every run shorter than ``min_duration`` seconds replaced by a neighbouring long run's code.

    A run lasts from its first frame's time to the next run's first frame (the last run to the
    last frame plus one frame period). A short run takes the code of the latest long run before
    it, or else of the first long run after it; a run never borrows from another pair, nor from
    another segment of the ``within`` labels (so that debouncing RCC-8 inside contact cannot undo
    contact). Where a segment has no long run, its runs stay as they are.
    """
    n_frames, n_pairs = codes.shape
    if min_duration <= 0 or n_frames < 2:
        return codes
    r = Runs.of(codes, within)
    # A tiny slack: six frames at 30 Hz last 0.2 s, whatever the rounding of the timestamps.
    shortest = min_duration - 1e-6
    long_run = times[np.minimum(r.last + 1, n_frames - 1)] - times[r.first] >= shortest
    # A run that ends with the recording lasts one frame period more; only those that need it are given it.
    unsure = (r.last == n_frames - 1) & ~long_run
    if unsure.any():
        long_run[unsure] = times[-1] + frame_period(times) - times[r.first[unsure]] >= shortest
    index = np.arange(len(r.code))
    latest = np.maximum.accumulate(np.where(long_run, index, -1))
    latest_ok = (latest >= 0) & (r.group[np.maximum(latest, 0)] == r.group)
    following = np.minimum.accumulate(np.where(long_run, index, len(index))[::-1])[::-1]
    following_ok = (following < len(index)) & (r.group[np.minimum(following, len(index) - 1)] == r.group)
    source = np.where(latest_ok, latest, np.where(following_ok, following, index))
    return np.repeat(r.code[source], r.last - r.first + 1).reshape(n_pairs, n_frames).T.copy()


@dataclass(frozen=True, eq=False)
class FluentTable:
    """Intervals in which relations hold, as dictionary-encoded columns of ``K`` rows.

    ``relation``, ``subject``, ``object`` index the name tuples ``relation_names`` and
    ``entity_names`` (``object`` is -1 for one-place relations); ``start_frame``/``end_frame`` are
    the source's frame numbers (end inclusive), ``start_time``/``end_time`` seconds. Rows are
    sorted by relation, subject, object, start.
    """

    relation_names: tuple[str, ...]
    entity_names: tuple[str, ...]
    relation: np.ndarray      # (K,) int32
    subject: np.ndarray       # (K,) int32
    object: np.ndarray        # (K,) int32, -1 = none
    start_frame: np.ndarray   # (K,) int64
    end_frame: np.ndarray     # (K,) int64
    start_time: np.ndarray    # (K,) float64
    end_time: np.ndarray      # (K,) float64

    def __len__(self) -> int:
        return len(self.relation)

    @staticmethod
    def concatenate(relation_names: Sequence[str], entity_names: Sequence[str],
                    parts: Iterable[tuple[np.ndarray, ...]]) -> FluentTable:
        """A sorted table from parts: tuples of the columns' arrays, in :data:`COLUMNS` order (names as indices)."""
        parts = list(parts)
        dtypes = (np.int32, np.int32, np.int32, np.int64, np.int64, np.float64, np.float64)
        columns = [np.concatenate([p[i] for p in parts]).astype(d) if parts else np.empty(0, d)
                   for i, d in enumerate(dtypes)]
        order = np.lexsort((columns[3], columns[2], columns[1], columns[0]))
        return FluentTable(tuple(relation_names), tuple(entity_names), *(c[order] for c in columns))

    def column(self, name: str) -> np.ndarray:
        """One column decoded: names as a ``str`` array for ``relation``/``subject``/``object``, else numbers."""
        if name == "relation":
            return np.asarray(self.relation_names, dtype=str)[self.relation] if len(self) else np.empty(0, str)
        if name in ("subject", "object"):
            names = np.asarray((*self.entity_names, ""), dtype=str)  # index -1 -> ""
            return names[getattr(self, name)] if len(self) else np.empty(0, str)
        if name in COLUMNS:
            return getattr(self, name)
        raise KeyError(f"no column {name!r} (columns: {', '.join(COLUMNS)})")

    def select(self, relation: str | None = None, subject: str | None = None, object: str | None = None
               ) -> FluentTable:
        """The rows of one relation and/or subject and/or object (``object=""`` for one-place relations)."""
        keep = np.ones(len(self), dtype=bool)
        for value, codes, names in ((relation, self.relation, self.relation_names),
                                    (subject, self.subject, self.entity_names),
                                    (object, self.object, self.entity_names)):
            if value is None:
                continue
            index = -1 if value == "" else (names.index(value) if value in names else -2)
            keep &= codes == index
        return self._take(keep)

    def _take(self, rows: np.ndarray) -> FluentTable:
        return FluentTable(self.relation_names, self.entity_names,
                           *(getattr(self, c)[rows] for c in ("relation", "subject", "object", "start_frame",
                                                                "end_frame", "start_time", "end_time")))

    def holds_at(self, relation: str, subject: str, object: str = "",
                 at: float | np.ndarray = 0.0) -> np.bool_ | np.ndarray:
        """``holds-at(relation(subject, object), t)`` for time(s) ``at`` in seconds: a bool (array).

        True when ``t`` lies in one of the relation's intervals for that subject and object
        (``start_time <= t <= end_time``).
        """
        rows = self.select(relation, subject, object)
        t = np.asarray(at, dtype=np.float64)
        inside = (rows.start_time <= t[..., None]) & (t[..., None] <= rows.end_time)
        return inside.any(axis=-1)

    def holds_in(self, relation: str, subject: str, object: str = "") -> np.ndarray:
        """``(K, 2)`` the ``(start_time, end_time)`` intervals in which the relation holds, in time order."""
        rows = self.select(relation, subject, object)
        return np.column_stack([rows.start_time, rows.end_time])

    def counts(self) -> dict[str, tuple[int, float]]:
        """Per relation: the number of intervals and their total duration in seconds (the summary of a grounding)."""
        n = np.bincount(self.relation, minlength=len(self.relation_names))
        seconds = np.bincount(self.relation, weights=self.end_time - self.start_time,
                              minlength=len(self.relation_names))
        return {name: (int(n[i]), float(seconds[i])) for i, name in enumerate(self.relation_names) if n[i]}

    # --- files ------------------------------------------------------------------------------------

    def write(self, path: str | Path) -> Path:
        """Write the table as ``.csv`` or ``.parquet`` (by suffix); returns the path."""
        path = Path(path)
        if path.suffix == ".csv":
            self.write_csv(path)
        elif path.suffix == ".parquet":
            self.write_parquet(path)
        else:
            raise ConfigError(f"{path}: unknown fluent table suffix {path.suffix!r} (expected .csv or .parquet)")
        return path

    def write_csv(self, path: str | Path) -> None:
        """Write a CSV file with a header row of :data:`COLUMNS`; times with microsecond precision."""
        import csv  # only for files: a build keeps its table in memory

        with open(path, "w", newline="", encoding="utf-8") as out:
            writer = csv.writer(out)
            writer.writerow(COLUMNS)
            writer.writerows(zip(self.column("relation").tolist(), self.column("subject").tolist(),
                                 self.column("object").tolist(), self.start_frame.tolist(), self.end_frame.tolist(),
                                 np.char.mod("%.6f", self.start_time).tolist(),
                                 np.char.mod("%.6f", self.end_time).tolist(), strict=True))

    def to_arrow(self):  # -> pyarrow.Table (pyarrow is optional)
        """The table as a ``pyarrow.Table`` with dictionary-encoded name columns."""
        pa = _pyarrow()
        entity = pa.array((*self.entity_names, ""), pa.string())
        obj = np.where(self.object < 0, len(self.entity_names), self.object)
        return pa.table({
            "relation": pa.DictionaryArray.from_arrays(pa.array(self.relation, pa.int32()),
                                                      pa.array(self.relation_names, pa.string())),
            "subject": pa.DictionaryArray.from_arrays(pa.array(self.subject, pa.int32()), entity),
            "object": pa.DictionaryArray.from_arrays(pa.array(obj, pa.int32()), entity),
            "start_frame": self.start_frame, "end_frame": self.end_frame,
            "start_time": self.start_time, "end_time": self.end_time,
        })

    def write_parquet(self, path: str | Path) -> None:
        """Write a Parquet file (needs ``pip install 'activitykg[parquet]'``)."""
        arrow = self.to_arrow()  # says how to install pyarrow when it is missing
        import pyarrow.parquet as pq

        pq.write_table(arrow, path)

    @staticmethod
    def read(path: str | Path) -> FluentTable:
        """Read a table written by :meth:`write` (``.csv`` or ``.parquet``)."""
        path = Path(path)
        if not path.is_file():
            raise RecordingError(path, "does not exist (expected a fluent table .csv or .parquet)")
        if path.suffix == ".parquet":
            _pyarrow()
            import pyarrow.parquet as pq

            data = pq.read_table(path).to_pydict()
            rows: list[Sequence] = list(zip(*(data[c] for c in COLUMNS), strict=True))
        elif path.suffix == ".csv":
            import csv

            with open(path, newline="", encoding="utf-8") as file:
                reader = csv.reader(file)
                header = next(reader, None)
                if header is None or tuple(header) != COLUMNS:
                    raise RecordingError(path, f"has header {header} (expected {','.join(COLUMNS)})", where="line 1")
                rows = list(reader)
        else:
            raise RecordingError(path, f"has suffix {path.suffix!r} (expected .csv or .parquet)")
        return _from_rows(path, rows)


def _from_rows(path: Path, rows: list[Sequence]) -> FluentTable:
    relations = sorted({str(r[0]) for r in rows})
    entities = sorted({str(r[i]) for r in rows for i in (1, 2)} - {""})
    rel_index = {name: i for i, name in enumerate(relations)}
    ent_index = {name: i for i, name in enumerate(entities)} | {"": -1}
    try:
        parts = (np.array([rel_index[str(r[0])] for r in rows]), np.array([ent_index[str(r[1])] for r in rows]),
                 np.array([ent_index[str(r[2])] for r in rows]), np.array([int(r[3]) for r in rows]),
                 np.array([int(r[4]) for r in rows]), np.array([float(r[5]) for r in rows]),
                 np.array([float(r[6]) for r in rows]))
    except (ValueError, IndexError) as err:
        raise RecordingError(path, f"has a row that is not relation,subject,object,frame,frame,time,time ({err})"
                             ) from None
    return FluentTable.concatenate(relations, entities, [parts])


def _pyarrow():
    try:
        import pyarrow
    except ImportError:
        raise ActivityKGError("writing .parquet needs pyarrow: pip install 'activitykg[parquet]' "
                              "(or write .csv instead)") from None
    return pyarrow


class FluentBuilder:
    """Collects per-frame codes, family by family and chunk by chunk, into one :class:`FluentTable`.

    ``wanted(name)`` filters the relations emitted; ``both_directions`` adds the converse rows of
    two-place relations whose converse is known (r(b, a) for r(a, b)); ``derived`` adds the
    derived relations of JEPD families (unions of base relations, e.g. ``rcc8:c``).
    """

    def __init__(self, entity_names: Sequence[str], times: np.ndarray, frames: np.ndarray, min_duration: float,
                 *, wanted: Callable[[str], bool] | None = None, both_directions: bool = True,
                 derived: bool = True) -> None:
        self.entity_names = tuple(entity_names)
        self.times, self.frames = np.asarray(times, dtype=np.float64), np.asarray(frames, dtype=np.int64)
        self.min_duration = min_duration
        self.wanted = wanted or (lambda name: True)
        self.both_directions, self.derived = both_directions, derived
        self._names: dict[str, int] = {}
        # (relation, subject, object, first, last) int32 per part: 20 bytes a row, not the table's 44;
        # frames and times are looked up once, for the sorted rows (an hour of 20 entities has a million).
        self._parts: list[tuple[np.ndarray, ...]] = []

    def _ids(self, names: Sequence[str | None]) -> np.ndarray:
        """Relation ids of names (registering new ones); -1 for None or an unwanted name."""
        return np.array([self._names.setdefault(n, len(self._names)) if n is not None and self.wanted(n) else -1
                         for n in names], dtype=np.int32)

    def _add(self, relation: np.ndarray, pair: np.ndarray, first: np.ndarray, last: np.ndarray,
             subjects: np.ndarray, objects: np.ndarray) -> None:
        """Rows ``relation[k](subjects[pair[k]], objects[pair[k]])`` over frames ``first[k]..last[k]``; -1 = none."""
        keep = relation >= 0
        pair = pair[keep]
        self._parts.append(tuple(np.asarray(column, dtype=np.int32) for column in (
            relation[keep], subjects[pair], objects[pair], first[keep], last[keep])))

    def _directions(self, subjects: np.ndarray, objects: np.ndarray, forward: Sequence[str | None],
                    backward: Sequence[str | None] | None) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """``(ids, subjects, objects)`` of the forward rows and, with a converse, the backward rows."""
        out = [(self._ids(forward), subjects, objects)]
        if backward is not None and self.both_directions:
            out.append((self._ids(backward), objects, subjects))
        return out

    def family(self, fam: Family, codes: np.ndarray, subjects: np.ndarray, objects: np.ndarray, *,
               converse: bool = True, debounced: bool = False) -> None:
        """A JEPD family's codes ``(T, P)`` for pairs ``subjects[p] → objects[p]``, with converses and derived ones.

        ``converse=False`` for families whose relation of (b, a) is not a relabelling of (a, b)'s
        (LR: where a lies seen from b says nothing about where b lies seen from a). A derived
        relation holds over consecutive runs of its member codes, so it is read off the same runs.
        """
        if not debounced:
            codes = debounce(codes, self.times, self.min_duration)
        r = Runs.of(codes)
        known = r.code != UNKNOWN
        code = np.where(known, r.code, 0)
        names = [f"{fam.name}:{x.symbol}" for x in fam.base]
        backward = [f"{fam.name}:{x.converse or x.symbol}" for x in fam.base] if converse else None
        for ids, subj, obj in self._directions(subjects, objects, names, backward):
            self._add(np.where(known, ids[code], -1), r.pair, r.first, r.last, subj, obj)
        if not self.derived:
            return
        same_pair = r.pair[1:] == r.pair[:-1]
        for rel in fam.derived:
            member = np.isin(np.array(fam.symbols), rel.members)[code] & known
            joined = np.zeros(len(member), dtype=bool)  # run k continues the member stretch of run k - 1
            joined[1:] = same_pair & member[1:] & member[:-1]
            starts, ends = np.flatnonzero(member & ~joined), np.flatnonzero(member & ~np.append(joined[1:], False))
            back = [None, f"{fam.name}:{rel.converse}"] if converse and rel.converse else None
            for ids, subj, obj in self._directions(subjects, objects, [None, f"{fam.name}:{rel.symbol}"], back):
                self._add(np.full(len(starts), ids[1]), r.pair[starts], r.first[starts], r.last[ends], subj, obj)

    def relation(self, name: str, codes: np.ndarray, subjects: np.ndarray, objects: np.ndarray | None = None, *,
                 converse: str | None = None, debounced: bool = False) -> None:
        """A yes/no relation's codes ``(T, K)`` (1 holds, 0 not, UNKNOWN) for subjects (and objects).

        ``converse`` names the relation that holds of (object, subject) whenever this one holds of
        (subject, object) (``vertical:below`` for ``vertical:above``; the name itself when symmetric).
        """
        objects = np.full(len(subjects), -1) if objects is None else objects
        if not (self.wanted(name) or (converse and self.wanted(converse))):
            return
        if not debounced:
            codes = debounce(codes, self.times, self.min_duration)
        r = Runs.of(codes)
        holds = r.code == 1
        for ids, subj, obj in self._directions(subjects, objects, [None, name], [None, converse] if converse else None):
            self._add(np.where(holds, ids[1], -1), r.pair, r.first, r.last, subj, obj)

    def table(self) -> FluentTable:
        """Everything collected, as one sorted table (naming only the relations that hold somewhere)."""
        names = list(self._names)
        used = np.zeros(len(names), dtype=bool)
        for part in self._parts:
            used[part[0]] = True
        renumber = (np.cumsum(used) - 1).astype(np.int32)
        relation, subject, obj, first, last = (
            np.concatenate([p[k] for p in self._parts]) if self._parts else np.empty(0, np.int32) for k in range(5))
        relation = renumber[relation]
        start_frame = self.frames[first]
        order = np.lexsort((start_frame, obj, subject, relation))
        first, last = first[order], last[order]
        return FluentTable(tuple(n for n, u in zip(names, used, strict=True) if u), self.entity_names,
                           relation[order], subject[order], obj[order], start_frame[order], self.frames[last],
                           self.times[first], self.times[last])
