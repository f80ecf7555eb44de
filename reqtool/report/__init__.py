"""Report stage: writers of every output format (one module per format)."""
