"""Load stage: read requirement documents safely, with source positions, into typed models."""
