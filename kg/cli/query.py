"""``activitykg query``: run a named or given SPARQL query."""

from kg.cli.common import pending

register = pending("query", "knowledge-graph issue")
