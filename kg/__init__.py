"""The knowledge-graph side of activitykg: store, population, rules, reasoner, export, server and CLI.

``grounding`` turns recordings into qualitative facts without knowing RDF; ``kg`` turns those facts
into RDF in an Oxigraph store and serves, queries, reasons over and exports them.
"""
