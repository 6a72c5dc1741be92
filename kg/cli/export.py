"""``activitykg export``: export a recording's graph for KnowRob/openEASE and other tools."""

from kg.cli.common import pending

register = pending("export", "publishing issue")
