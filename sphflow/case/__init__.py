"""The case file: its schema (pydantic models), safe YAML with ``--set`` overrides, and the messages for bad input."""
