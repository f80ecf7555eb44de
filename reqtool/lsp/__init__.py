"""``reqtool lsp``: the language server for requirement documents and analysis files.

The editor features are plain functions on the project's state (``project``, ``hover``,
``completion``, ``actions``, ``text_spans``), computed by the same functions as ``reqtool
check``; only ``server`` imports pygls, and only when ``reqtool lsp`` runs.
"""
