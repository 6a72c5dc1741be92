"""The activitykg OWL 2 ontology: Turtle sources and their publishing."""
