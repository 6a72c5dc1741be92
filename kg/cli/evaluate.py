"""``activitykg evaluate``: score detected interactions against a dataset's ground truth."""

from kg.cli.common import pending

register = pending("evaluate", "knowledge-graph issue")
