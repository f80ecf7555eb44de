"""Trace stage: the traceability matrix and parent -> child coverage of a verification."""
