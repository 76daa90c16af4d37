"""The model: bodies, isolators and systems as frozen, validated values, with
their geometry, builders and frequency tables.  Imports nothing above it."""
