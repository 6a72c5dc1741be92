"""``activitykg serve``: a SPARQL endpoint with dereferenceable IRIs."""

from kg.cli.common import pending

register = pending("serve", "publishing issue")
