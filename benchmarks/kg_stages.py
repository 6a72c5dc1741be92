"""``python -m benchmarks.kg_stages TAKE STORE``: the stages of ``activitykg build TAKE --store STORE``, timed one by
one in this process without the CLI, as JSON seconds (what ``bench_kg`` holds the CLI's wall time against).

The process imports what the command imports before its first stage (the readers, the pipeline, the store) and
nothing more, so that what a stage imports on its first call (the classifier's compiled closure, …) counts in
the stage here as it does in the command. ``load`` is the command's: open the new store, load the recording and
the ontology into it, close it.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from activitykg.grounding.readers import read
from activitykg.kg.pipeline import Settings, build, load_into
from activitykg.kg.store import GraphStore

#: The stages of :func:`activitykg.kg.pipeline.build`, in its ``seconds``.
BUILD_STAGES = ("ground", "populate", "rules", "classify")


def stages(take: Path, folder: Path) -> dict[str, float]:
    """The seconds of each stage of building ``take`` into a new store at ``folder``."""
    started = time.perf_counter()
    recording = read(take)
    seconds = {"read": time.perf_counter() - started}
    built = build(recording, Settings())
    seconds |= {step: built.seconds[step] for step in BUILD_STAGES}
    started = time.perf_counter()
    store = GraphStore(folder)
    load_into(store, built)
    store.close()
    seconds["load"] = time.perf_counter() - started
    return seconds


if __name__ == "__main__":
    print(json.dumps(stages(Path(sys.argv[1]), Path(sys.argv[2]))))
