"""``activitykg ground``: read, ground, load into the store, run rules and reasoner."""

from kg.cli.common import pending

register = pending("ground", "grounding and knowledge-graph issues")
