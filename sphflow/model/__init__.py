"""From a case to a model: the term table, the plugin registry, compose, and every refusal (checks)."""
