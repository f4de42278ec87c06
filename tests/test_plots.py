"""The standard plots of a run: what each panel's axis says."""

from __future__ import annotations

import numpy as np

from afsmc_pin.experiments.reports import plots


def test_orientation_rows_of_the_position_plot_are_in_radians(tmp_path, monkeypatch):
    labels: dict[str, list[str]] = {}

    def keep_labels(figure, path):
        labels[path.name] = [axis.get_ylabel() for axis in figure.axes]
        return path

    monkeypatch.setattr(plots, "save_time_figure", keep_labels)
    t = np.linspace(0.0, 1.0, 5)
    arrays = {"t": t, "F": np.zeros((5, 1)), "F_d": np.zeros((5, 1)), "x": np.zeros((5, 4)),
              "x_d": np.zeros((5, 4)), "tau": np.zeros((5, 2)), "q": np.zeros((5, 2)),
              "s": np.zeros((5, 2))}  # fmt: skip
    plots.plot_run(arrays, ["x", "z", "rx", "rz"], tmp_path)
    assert labels["position.png"] == ["x [m]", "z [m]", "rx [rad]", "rz [rad]"]
