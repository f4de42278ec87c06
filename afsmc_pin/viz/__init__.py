"""Meshcat views of runs: live, replay, and a self-contained HTML export.

The names below are imported on first use (PEP 562), so that importing a light sub-module
such as :mod:`afsmc_pin.viz.frames` (the CLI's parser does) does not load meshcat.
"""

from __future__ import annotations

import importlib
from typing import Any

#: Public name -> sub-module that defines it.
_EXPORTS = {
    "HtmlExport": "html_export",
    "export_html": "html_export",
    "LiveView": "live",
    "open_live_view": "live",
    "Replay": "replay",
    "show_run": "replay",
    "RunData": "run_data",
    "load_run": "run_data",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'afsmc_pin.viz' has no attribute '{name}'")
    return getattr(importlib.import_module(f"afsmc_pin.viz.{_EXPORTS[name]}"), name)
