"""Writes ``generated/`` from the registry: ``python -m codegen`` (``--check`` to compare)."""
