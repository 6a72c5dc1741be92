"""``activitykg serve``: the knowledge graph published as Linked Data and a SPARQL 1.1 endpoint.

- :mod:`activitykg.kg.server.app` — the Starlette application: SPARQL 1.1 Protocol (``/query``, ``/update``),
  Graph Store Protocol (``/store``), service description, dereferenceable IRIs, the ontology's
  documentation; :func:`activitykg.kg.server.app.serve` runs it with uvicorn.
- :mod:`activitykg.kg.server.executor` — where queries run: pools of worker processes, so that a query past its
  timeout is stopped by ending its process (Oxigraph evaluates in Rust, holding the GIL, and cannot be
  interrupted from Python), while the other workers go on answering.
- :mod:`activitykg.kg.server.tasks` — what a worker process does: queries, descriptions and writes on the store.
- :mod:`activitykg.kg.server.protocol` — reading SPARQL 1.1 Protocol requests, strictly (UTF-8, IRIs).
- :mod:`activitykg.kg.server.update_dataset` — the union of the graphs as the dataset of an update's ``WHERE``.
- :mod:`activitykg.kg.server.body_limit` — request bodies over ``--max-request-mb`` refused before they are read.
- :mod:`activitykg.kg.server.negotiation` — media types and ``Accept`` negotiation.
- :mod:`activitykg.kg.server.pages` — the HTML pages for browsers.
- :mod:`activitykg.kg.server.errors` — errors with their HTTP status.

This module imports nothing, so that a worker process starts quickly.
"""
