"""Relation calculi over whole arrays: geometry in, ``(T, P)`` int8 codes of :mod:`grounding.families` out."""
