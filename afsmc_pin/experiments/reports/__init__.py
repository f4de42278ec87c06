"""Rendering what runs and studies produce: documents, tables, plots.

A document model written as Markdown and HTML (``document``), Markdown tables
(``markdown``) and PNG plots of a run (``plots``).

They know formats, not experiments: runs and studies import them, never the reverse.
"""
