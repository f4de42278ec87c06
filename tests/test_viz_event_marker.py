"""The replay marks scheduled events: a marker at the tool, shown while an event acts."""

from __future__ import annotations

import numpy as np
from viz_runs import make_run

from afsmc_pin.viz import export_html, load_run
from afsmc_pin.viz.event_marker import MIN_SHOWN
from afsmc_pin.viz.html_export import page_commands


def test_replay_shows_the_event_marker_only_while_an_event_acts(tmp_path):
    run_dir = make_run(
        tmp_path / "gap", "--set", "simulation.duration=0.5",
        "--set", "events=[{type: gap, at: 0.2, duration: 0.01, depth: 0.001}]",
    )  # fmt: skip
    run = load_run(run_dir)
    export = export_html(run, tmp_path / "replay.html")
    animation = next(
        c for c in page_commands(export.path.read_text(encoding="utf-8"))
        if c["type"] == "set_animation"
    )  # fmt: skip
    tracks = {
        (entry["path"], track["name"]): track["keys"]
        for entry in animation["animations"]
        for track in entry["clip"]["tracks"]
    }
    keys = tracks[("/meshcat/afsmc_pin/event", ".scale")]
    times = run.t[export.replay.frames.indices]
    shown = np.array([key["value"][0] for key in keys]) > 0.5
    expected = (times >= 0.2) & (times < 0.2 + MIN_SHOWN)
    assert expected.any() and np.array_equal(shown, expected)
