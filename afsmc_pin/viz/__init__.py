"""Meshcat views of runs: live, replay, and a self-contained HTML export."""

from afsmc_pin.viz.html_export import HtmlExport, export_html
from afsmc_pin.viz.live import LiveView, open_live_view
from afsmc_pin.viz.replay import Replay, show_run
from afsmc_pin.viz.run_data import RunData, load_run

__all__ = [
    "HtmlExport",
    "LiveView",
    "Replay",
    "RunData",
    "export_html",
    "load_run",
    "open_live_view",
    "show_run",
]
