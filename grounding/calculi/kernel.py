"""The compiled core of reasoning: path consistency with a work queue, and refinement search with closure.

Why numba: path consistency revises one arc at a time, and each revision decides which arcs come
next, so the work is sequential per arc. Vectorising the inner loop over the third node with numpy
pays numpy's call overhead once per arc, which is more than the revision itself; compiled, the loop
pays nothing per call (the figures against GQR: ``docs/benchmarks/qualitative.md``). ``cache=True``
keeps the compiled code on disk, so only a process that finds no cache pays the compile time.

Layout shared by all functions here (``n`` nodes, relations as ``uint16`` bitsets, see
:class:`~activitykg.grounding.calculi.algebra.KernelTables`):

* ``m``: ``(n, n)`` relation matrix, ``m[b, a] == converse[m[a, b]]`` always; the diagonal is
  not read (constraints of a node with itself are the caller's business).
* ``queue``: ``(n * (n - 1) // 2, 2)`` int32 ring buffer of arcs ``(a, b)``, ``a < b``; ``queued``:
  ``(n, n)`` bool, True while ``(a, b)`` is in it. Both are empty between calls.
* ``log``: ``(capacity, 4)`` int32 rows ``(a, b, old relation of (a, b), c)``: ``(a, b)`` was
  narrowed through node ``c`` (``m[a, b] &= m[a, c] ∘ m[c, b]``), or ``c = -1`` when search
  assigned it. It lets search undo and explanations replay the derivation.
"""

from __future__ import annotations

import numba
import numpy as np

#: Outcomes of :func:`search`.
FOUND, INCONSISTENT, UNFINISHED = 0, 1, 2
#: Phases of a resumable search (``state[PHASE]``): choose a decision, or undo one that failed.
_CHOOSE, _FAILED = 0, 1
#: Fields of the search state (int64 array): phase, depth of the decision stack, log length, then
#: statistics: positive decisions, negative decisions (a decision undone and its relation's rest
#: taken instead), closures, deepest stack, and the number of positive decisions made before every
#: relation was in the subalgebra (-1 until then: after it, consistency is decided).
PHASE, DEPTH, LOG_LEN, POSITIVE, NEGATIVE, CLOSURES, DEEPEST, DECIDED_AT = range(8)
STATE_SIZE = 8


@numba.njit(cache=True, inline="always")
def compose(table: np.ndarray, width: int, r: int, s: int) -> int:
    """``r ∘ s`` through the chunked lookup table ``(chunks, chunks, 2**width, 2**width)``."""
    chunks = table.shape[0]
    if chunks == 1:
        return int(table[0, 0, r, s])
    mask = (1 << width) - 1
    out = 0
    for p in range(chunks):
        rp = (r >> (p * width)) & mask
        if rp == 0:
            continue
        for q in range(chunks):
            sq = (s >> (q * width)) & mask
            if sq != 0:
                out |= int(table[p, q, rp, sq])
    return out


@numba.njit(cache=True, inline="always")
def _log(log, log_len, a, b, old, via):
    """Append ``(a, b, old, via)`` to the log; returns the new length."""
    if log_len >= log.shape[0]:  # cannot happen while every entry removes a base relation; guards memory
        raise IndexError("reasoning log full: a logged change removed no base relation")
    log[log_len, 0] = a
    log[log_len, 1] = b
    log[log_len, 2] = old
    log[log_len, 3] = via
    return log_len + 1


@numba.njit(cache=True, inline="always")
def _narrow(m, converse, queue, queued, tail, count, log, log_len, logging, a, b, new, via):
    """Set ``m[a, b] = new`` (and its converse), log it, enqueue the arc; returns ``(tail, count, log_len)``."""
    if logging:
        log_len = _log(log, log_len, a, b, m[a, b], via)
    m[a, b] = new
    m[b, a] = converse[new]
    lo, hi = (a, b) if a < b else (b, a)
    if not queued[lo, hi]:
        queued[lo, hi] = True
        queue[tail, 0] = lo
        queue[tail, 1] = hi
        tail = (tail + 1) % queue.shape[0]
        count += 1
    return tail, count, log_len


@numba.njit(cache=True)
def close(m: np.ndarray, converse: np.ndarray, table: np.ndarray, width: int, universal: int,
          start: np.ndarray, queue: np.ndarray, queued: np.ndarray, log: np.ndarray, log_len: int,
          logging: bool) -> tuple[bool, int, int, int, int]:
    """Algebraic closure of ``m`` in place, revising from the arcs ``start`` ``(s, 2)`` (``a < b``).

    Each arc taken from the queue narrows, for every third node ``k``, the two arcs it composes
    into; an arc that narrows is queued again. Stops at a fixpoint or at the first empty relation.
    Returns ``(closed, log_len, a, b, c)``: on failure ``(a, b)`` would become empty through ``c``
    (left unchanged in ``m``), or ``c = -1`` when a start arc is empty already; otherwise
    ``a = b = c = -1``.
    """
    n = m.shape[0]
    cap = queue.shape[0]
    tail = 0
    count = 0
    for s in range(start.shape[0]):
        a, b = start[s, 0], start[s, 1]
        if m[a, b] == 0:
            for t in range(count):  # leave the queue empty for the next call
                queued[queue[t, 0], queue[t, 1]] = False
            return False, log_len, a, b, -1
        if not queued[a, b]:
            queued[a, b] = True
            queue[tail, 0] = a
            queue[tail, 1] = b
            tail = (tail + 1) % cap
            count += 1
    head = (tail - count) % cap
    fail_a, fail_b, fail_c = -1, -1, -1
    while count > 0 and fail_a < 0:
        i, j = queue[head, 0], queue[head, 1]
        head = (head + 1) % cap
        count -= 1
        queued[i, j] = False
        rij = int(m[i, j])  # constant while (i, j) is revised from: only arcs with k change
        # The two revisions are written out: a shared per-k helper was not inlined (several times slower).
        for k in range(n):
            if k in (i, j):
                continue
            rjk = int(m[j, k])
            if rjk != universal:  # r ∘ universal is universal: nothing to learn
                rik = int(m[i, k])
                new = rik & compose(table, width, rij, rjk)
                if new != rik:
                    if new == 0:
                        fail_a, fail_b, fail_c = i, k, j
                        break
                    tail, count, log_len = _narrow(m, converse, queue, queued, tail, count, log, log_len,
                                                   logging, i, k, new, j)
            rki = int(m[k, i])
            if rki != universal:
                rkj = int(m[k, j])
                new = rkj & compose(table, width, rki, rij)
                if new != rkj:
                    if new == 0:
                        fail_a, fail_b, fail_c = k, j, i
                        break
                    tail, count, log_len = _narrow(m, converse, queue, queued, tail, count, log, log_len,
                                                   logging, k, j, new, i)
    while count > 0:  # leave the queue empty for the next call
        queued[queue[head, 0], queue[head, 1]] = False
        head = (head + 1) % cap
        count -= 1
    return fail_a < 0, log_len, fail_a, fail_b, fail_c


@numba.njit(cache=True)
def _undo(m: np.ndarray, converse: np.ndarray, log: np.ndarray, log_len: int, position: int) -> int:
    """Restore the relations logged after ``position``, newest first; returns the new log length."""
    for t in range(log_len - 1, position - 1, -1):
        a, b, old = log[t, 0], log[t, 1], log[t, 2]
        m[a, b] = old
        m[b, a] = converse[old]
    return position


@numba.njit(cache=True)
def _learn(learned: np.ndarray, a: int, b: int, c: int, bump: float) -> None:
    """Weigh the arcs of a failed triple ``(a, b)`` through ``c`` more (``c = -1``: the arc alone)."""
    learned[a, b] += bump
    learned[b, a] += bump
    if c >= 0:
        learned[a, c] += bump
        learned[c, a] += bump
        learned[c, b] += bump
        learned[b, c] += bump


@numba.njit(cache=True)
def _choose(m: np.ndarray, member: np.ndarray, weight: np.ndarray, popcount: np.ndarray,
            learned: np.ndarray, decided: bool) -> tuple[int, int]:
    """The arc to decide next: lightest relation per learned weight, outside the subalgebra while
    any is (``decided`` False), else any that is not a base relation; ``(-1, -1)`` when none is left."""
    n = m.shape[0]
    best, best_a, best_b = np.inf, -1, -1
    for a in range(n):
        for b in range(a + 1, n):
            r = m[a, b]
            if (popcount[r] > 1) if decided else (not member[r]):
                score = weight[r] / learned[a, b]
                if score < best:
                    best, best_a, best_b = score, a, b
    return best_a, best_b


@numba.njit(cache=True)
def search(m: np.ndarray, converse: np.ndarray, table: np.ndarray, width: int, universal: int,
           member: np.ndarray, first: np.ndarray, weight: np.ndarray, popcount: np.ndarray,
           queue: np.ndarray, queued: np.ndarray, log: np.ndarray, stack: np.ndarray, learned: np.ndarray,
           refine: bool, state: np.ndarray, budget: int) -> int:
    """Refinement search over a tractable subalgebra with closure after each decision; ``m`` must be closed.

    Two-way branching as in GQR: a positive decision narrows the arc chosen by :func:`_choose` to
    ``first[r]`` (``(2**B,)`` uint16: the heaviest piece of ``r``'s split into ``member`` s, or a
    base relation of a member), and closes from it; when that fails, the negative decision gives the
    arc the rest ``r & ~first[r]``. Failures weigh the arcs of the failed triple in ``learned``
    ``(n, n)`` float64 (ones to begin) by how shallow they were, so that the arcs that fail early get
    decided first (GQR's dom/wdeg with weights). Once every relation is a member, the network is
    consistent (``state[DECIDED_AT]`` is set) and, if ``refine``, the same search refines it to a
    scenario, which closure alone guarantees. ``stack``: ``(arcs * B, 4)`` int32 frames ``(a, b, piece, log
    length)``, the piece negated (``~piece``) once the negative decision is taken; ``state``: int64
    ``(STATE_SIZE,)``, zeros to begin but ``LOG_LEN`` and ``DECIDED_AT = -1``. Stops after
    ``budget`` closures with :data:`UNFINISHED` (call again to go on), or returns :data:`FOUND`
    (``m`` is closed, of base relations if ``refine``, else of members) or :data:`INCONSISTENT`.
    """
    arc = np.empty((1, 2), dtype=np.int32)
    phase, depth, log_len = state[PHASE], state[DEPTH], state[LOG_LEN]
    steps = 0
    outcome = UNFINISHED
    while steps < budget:
        if phase == _CHOOSE:
            a, b = _choose(m, member, weight, popcount, learned, state[DECIDED_AT] >= 0)
            if a < 0 and state[DECIDED_AT] < 0:
                state[DECIDED_AT] = state[POSITIVE]
                if refine:
                    a, b = _choose(m, member, weight, popcount, learned, True)
            if a < 0:
                outcome = FOUND
                break
            new = int(first[m[a, b]])
            stack[depth, 0], stack[depth, 1], stack[depth, 2], stack[depth, 3] = a, b, new, log_len
            depth += 1
            state[DEEPEST] = max(state[DEEPEST], depth)
            state[POSITIVE] += 1
        else:
            while depth > 0 and stack[depth - 1, 2] < 0:  # negative decisions failed too: undo further
                depth -= 1
            if depth == 0:
                outcome = INCONSISTENT
                break
            f = depth - 1
            log_len = _undo(m, converse, log, log_len, stack[f, 3])
            a, b, piece = stack[f, 0], stack[f, 1], stack[f, 2]
            new = int(m[a, b]) & ~piece
            stack[f, 2] = ~piece
            state[NEGATIVE] += 1
        log_len = _log(log, log_len, a, b, m[a, b], -1)
        m[a, b] = new
        m[b, a] = converse[new]
        arc[0, 0] = a
        arc[0, 1] = b
        closed, log_len, fa, fb, fc = close(m, converse, table, width, universal, arc, queue, queued, log, log_len,
                                            True)
        state[CLOSURES] += 1
        steps += 1
        if closed:
            phase = _CHOOSE
        else:
            _learn(learned, fa, fb, fc, float(state[DEEPEST] - depth + 1))
            phase = _FAILED
    state[PHASE], state[DEPTH], state[LOG_LEN] = phase, depth, log_len
    return outcome
