"""Reasoner-derived classes: the recording's individuals classified with the ontology's defined classes.

The inferred types land in the recording's separate inferred graph (``<recording>/inferred``), so
they can be dropped and recomputed without touching the grounded data.
"""

from __future__ import annotations

from kg.store import GraphData, GraphStore, StoreError
from ontology.namespaces import inferred_graph

#: The reasoners to choose from; ``none`` writes an empty inferred graph.
REASONERS = ("none",)
DEFAULT = "none"


def infer(store: GraphStore, graph: str, reasoner: str = DEFAULT) -> GraphData:
    """The inferred graph of the recording graph ``graph`` in ``store``."""
    if reasoner not in REASONERS:
        raise StoreError(f"unknown reasoner {reasoner!r} (expected one of {', '.join(REASONERS)})")
    return GraphData(str(inferred_graph(graph)), b"")
