"""``activitykg explain``: an interaction and the fluents that ground it."""

from kg.cli.common import pending

register = pending("explain", "knowledge-graph issue")
