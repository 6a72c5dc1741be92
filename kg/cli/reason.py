"""``activitykg reason``: algebraic closure and consistency of qualitative networks."""

from kg.cli.common import pending

register = pending("reason", "qualitative-reasoning issue")
