"""The grounding layer: recordings of people and objects into qualitative space-time facts.

It knows nothing of RDF. ``grounding.readers`` reads recordings, ``grounding.recording`` holds them,
``grounding.scenes`` generates the paper's example, ``grounding.families`` names every relation,
and ``grounding.ground.ground(recording, config)`` turns a recording into the fluent intervals of
those relations (``grounding.fluents.FluentTable``).
"""
