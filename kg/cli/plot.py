"""``activitykg plot``: timelines of fluents and interactions, trajectories."""

from kg.cli.common import pending

register = pending("plot", "notebooks issue")
