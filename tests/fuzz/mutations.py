"""Hypothesis strategies that break real files the way files break: hostile values in JSON documents,
edited lines and tokens in text formats, damaged bytes.

Each strategy starts from a valid document (a real recording of ``../shared``, a shipped
configuration) and applies a few mutations, so that most examples are *nearly* valid: the inputs
that reach deep into a reader, where a missed check turns into a traceback or a silently wrong value.
"""

from __future__ import annotations

import copy
import json
import os
from collections.abc import Callable
from random import Random
from typing import Any

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

#: ``make fuzz`` sets ``ACTIVITYKG_FUZZ=fuzz``: many more examples, random each run; ``make test`` runs
#: the ``bounded`` profile: a few dozen examples per target, the same ones every run (derandomised, so
#: that CI is reproducible; a finding of ``make fuzz`` is added as an example where it belongs).
settings.register_profile("bounded", max_examples=60, deadline=None, derandomize=True, database=None,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile("fuzz", max_examples=1000, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
PROFILE = os.environ.get("ACTIVITYKG_FUZZ", "bounded")
FUZZ = settings.get_profile(PROFILE)

#: Values that readers get wrong: types JSON confuses (true is 1 to numpy), numbers beyond float64 or
#: float32, NaN spelled as text, empty and odd strings, containers where scalars belong.
HOSTILE_JSON: list[Any] = [None, True, False, 0, -1, 1, 2**31, 2**63, 10**400, -(10**400), 0.5, -0.0, 1e-320, 1e38,
                           3.5e38, 1e300, -1e300, 1e308, "", "0.3", "high", "NaN", "Infinity", "\u0000", "é", "\ud800",
                           [], [1, 2], {}, {"x0": 1}, [[[]]]]

#: Tokens for text formats (numbers at and past the limits, words where numbers go, separators).
HOSTILE_TOKENS = ["0", "-0", "1", "-1", "2", "25", "7", "nan", "NaN", "inf", "-inf", "1e309", "1e38", "3.5e38",
                  "1e-320", "99999999999999999999", "x", "high", "", " ", "(", ")", "( )", ".", "#", ":", "::",
                  "\t", "é", "\x00", "\"", "'", "<", ">", "{", "}", ";", "\\", "1.5.2", "0x10", "+5"]


def _paths(doc: Any, prefix: tuple = (), limit: int = 4000) -> list[tuple]:
    """Paths (keys and indexes) of every value in a JSON document, breadth first, at most ``limit``."""
    found, queue = [], [(prefix, doc)]
    while queue and len(found) < limit:
        path, value = queue.pop(0)
        found.append(path)
        if isinstance(value, dict):
            queue += [((*path, k), v) for k, v in value.items()]
        elif isinstance(value, list):
            # Long lists (one value per frame): their first and last few items stand for the others.
            indexes = list(range(len(value))) if len(value) <= 8 else [0, 1, 2, len(value) - 2, len(value) - 1]
            queue += [((*path, i), value[i]) for i in indexes]
    return found


def _parent(doc: Any, path: tuple) -> Any:
    for key in path[:-1]:
        doc = doc[key]
    return doc


# Where to mutate is chosen uniformly with a Random that hypothesis seeds (its own draws favour the first
# and the smallest choices, so the end of a file would hardly ever be reached); what to put there is
# drawn by hypothesis, which also tries its own floats, integers and strings.


def _hostile(draw: st.DrawFn, chance: Random, choices: list[Any], fallback: st.SearchStrategy) -> Any:
    return chance.choice(choices) if chance.random() < 0.7 else draw(fallback)


@st.composite
def mutated_json(draw: st.DrawFn, doc: Any, *, focus: Callable[[tuple], bool] = lambda _: True,
                 mutations: int = 3) -> Any:
    """``doc`` with 1..``mutations`` changes: a value replaced by a hostile one, a key or item removed, an
    item duplicated, a list truncated (paths for which ``focus`` is true are chosen among)."""
    doc = copy.deepcopy(doc)
    chance = draw(st.randoms(use_true_random=False))
    for _ in range(draw(st.integers(1, mutations))):
        paths = [p for p in _paths(doc) if p and focus(p)]
        if not paths:
            break
        path = chance.choice(paths)
        parent, key = _parent(doc, path), path[-1]
        action = chance.choice(["replace", "replace", "replace", "remove", "duplicate", "truncate"])
        if action == "replace":
            parent[key] = _hostile(draw, chance, HOSTILE_JSON, st.floats() | st.integers() | st.text(max_size=5))
        elif action == "remove":
            del parent[key]
        elif action == "duplicate" and isinstance(parent, list):
            parent.insert(key, copy.deepcopy(parent[key]))
        elif action == "truncate" and isinstance(parent[key], list):
            del parent[key][chance.randint(0, len(parent[key])):]
    return doc


def json_text(doc: Any) -> str:
    """A document as JSON text, the way hostile files are written: NaN and Infinity included."""
    return json.dumps(doc)


@st.composite
def mutated_lines(draw: st.DrawFn, text: str, *, mutations: int = 3) -> str:
    """``text`` with 1..``mutations`` line edits: a token replaced by a hostile one, a line removed,
    duplicated, swapped with its neighbour, or cut short; sometimes the file is cut."""
    lines = text.split("\n")
    chance = draw(st.randoms(use_true_random=False))
    for _ in range(draw(st.integers(1, mutations))):
        if not lines:
            break
        at = chance.randrange(len(lines))
        action = chance.choice(["token", "token", "token", "remove", "duplicate", "swap", "cut", "truncate"])
        if action == "token":
            tokens = lines[at].split(" ")
            tokens[chance.randrange(len(tokens))] = _hostile(draw, chance, HOSTILE_TOKENS, st.text(max_size=4))
            lines[at] = " ".join(tokens)
        elif action == "remove":
            del lines[at]
        elif action == "duplicate":
            lines.insert(at, lines[at])
        elif action == "swap" and at + 1 < len(lines):
            lines[at], lines[at + 1] = lines[at + 1], lines[at]
        elif action == "cut":
            lines[at] = lines[at][:chance.randint(0, len(lines[at]))]
        elif action == "truncate":
            del lines[at:]
    return "\n".join(lines)


@st.composite
def mutated_bytes(draw: st.DrawFn, data: bytes, *, mutations: int = 3) -> bytes:
    """``data`` with 1..``mutations`` byte edits: a byte replaced (``\\xff``, NUL, a quote, …), bytes
    inserted or deleted, the end cut off."""
    out = bytearray(data)
    chance = draw(st.randoms(use_true_random=False))
    for _ in range(draw(st.integers(1, mutations))):
        at = chance.randint(0, len(out))
        action = chance.choice(["replace", "insert", "delete", "truncate"])
        junk = _hostile(draw, chance, [b"\xff", b"\x00", b"\xc3", b'"', b"<", b"{", b"}", b"\\", b"\n", b"."],
                        st.binary(min_size=1, max_size=4))
        if action == "replace" and at < len(out):
            out[at:at + 1] = junk
        elif action == "insert":
            out[at:at] = junk
        elif action == "delete":
            del out[at:at + chance.randint(1, 8)]
        elif action == "truncate":
            del out[at:]
    return bytes(out)
