"""``activitykg ontology``: publish the ontology as Turtle, RDF/XML, JSON-LD, N-Triples or HTML."""

from kg.cli.common import pending

register = pending("ontology", "ontology issue")
