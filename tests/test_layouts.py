"""Workspace layouts: each declared once; its size and views tile the buffer exactly.

A layout declaration is a ``NamedTuple`` of shapes (:func:`afsmc_pin.workspace.carve`). These
tests find every declaration of the controllers, check that its parts follow each other
with no gap and no overlap and fill :func:`~afsmc_pin.workspace.layout_size` floats, that the
views carved in a kernel are those carved in Python, that each built-in controller's
workspace is its declaration, and that the nominal run works with the JIT off (pdb, coverage).
"""

from __future__ import annotations

import importlib
import os
import pkgutil
import subprocess
import sys

import numba
import numpy as np
import pytest

import afsmc_pin.controllers
from afsmc_pin.controllers.sliding_mode.afsmc import AFSMCWorkspace
from afsmc_pin.controllers.task_space.hybrid_pid import HybridWorkspace
from afsmc_pin.controllers.task_space.task_space_controller import SCALAR_SETTINGS
from afsmc_pin.experiments import load_config, run_experiment
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.simulation import load_log
from afsmc_pin.workspace import Dims, carve, layout_size, layout_spans


def _declarations():
    """Every layout declaration of the controllers' modules (a NamedTuple of shapes)."""
    found = {}
    package = afsmc_pin.controllers
    for module_info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
        module = importlib.import_module(module_info.name)
        for value in vars(module).values():
            fields = getattr(value, "_fields", None)
            defaults = getattr(value, "_field_defaults", None)
            if isinstance(value, type) and fields and defaults and set(fields) == set(defaults):
                found[f"{value.__module__}.{value.__qualname__}"] = value
    return found


DECLARATIONS = _declarations()
#: Sizes to lay the declarations out in: the paper's arm, a redundant arm, an orientation task.
DIMS = [Dims(2, 2, 1, 6), Dims(3, 2, 1, 5), Dims(7, 6, 1, 6), Dims(6, 3, 2, 7)]


def test_every_controller_family_declares_its_layouts():
    names = {name.rpartition(".")[2] for name in DECLARATIONS}
    assert {
        "FeedbackBuffers", "SlidingSignals", "SlidingMatrices", "AFSMCState", "AFSMCLaw",
        "AFSMCWorkspace", "ModelLaw", "MotionBuffers", "IdealWorkspace", "StepSignals",
        "StepMatrices", "PostureSettings", "HybridGains", "HybridWorkspace", "ImpedanceGains",
        "ImpedanceWorkspace",
    } <= names  # fmt: skip


@pytest.mark.parametrize("name", sorted(DECLARATIONS))
@pytest.mark.parametrize("dims", DIMS, ids=str)
def test_a_layout_tiles_its_buffer_with_no_gap_and_no_overlap(name, dims):
    declaration = DECLARATIONS[name]
    spans = layout_spans(declaration, dims)
    size = layout_size(declaration, dims)
    assert spans[0][1] == 0 and spans[-1][2] == size
    for (_, _, end), (part, start, _) in zip(spans, spans[1:], strict=False):
        assert start == end, part  # no gap, no overlap
    # The views carved in Python are those spans: each part's floats, once.
    buffer = np.zeros(size + 3)
    views = carve(declaration, buffer, 0, dims)
    assert views[1] == size
    owner = np.full(size + 3, -1)
    for index, (part, start, end) in enumerate(spans):
        view = _leaf(views[0], part)
        assert view.size == end - start, part
        assert (
            view.flags.c_contiguous and np.shares_memory(view, buffer[start:end]) or not view.size
        )
        view[...] = index + 1
        owner[start:end] = index
    np.testing.assert_array_equal(buffer[:size], owner[:size] + 1)
    assert not buffer[size:].any()  # nothing past the end
    with pytest.raises(ValueError, match="too small"):
        carve(declaration, np.zeros(size - 1), 0, dims) if size else _raise_too_small()


def _raise_too_small():
    raise ValueError("too small")


def _leaf(views, dotted):
    for name in dotted.split("."):
        views = getattr(views, name)
    return views


@numba.njit
def _mark_in_a_kernel(workspace, dims):
    """Marks in a few parts of AFSMC's workspace, carved by the generated kernel code."""
    ws = carve(AFSMCWorkspace, workspace, 0, dims)[0]
    ws.sliding.s[:] = 1.0
    ws.signals.theta_hat[1, :] = 2.0
    ws.signals.s_integral[:] = 3.0
    ws.rest.coordinates.T[0, 1] = 4.0
    ws.feedback.K_hat[0, 0] = 5.0
    ws.table[-1, -1] = 6.0
    return carve(AFSMCWorkspace, workspace, 0, dims)[1]


@numba.njit
def _mark_hybrid_in_a_kernel(workspace, dims):
    ws = carve(HybridWorkspace, workspace, 0, dims)[0]
    ws.gains.force_damping[0] = 7.0
    ws.matrices.rotation_scratch[2, 8] = 8.0
    ws.settings.scalars[:] = 9.0
    return carve(HybridWorkspace, workspace, 0, dims)[1]


def test_a_kernel_carves_the_views_python_carves():
    dims = Dims(3, 2, 1, 6)
    in_kernel = np.zeros(layout_size(AFSMCWorkspace, dims))
    assert _mark_in_a_kernel(in_kernel, dims) == in_kernel.size
    in_python = np.zeros(in_kernel.size)
    ws = carve(AFSMCWorkspace, in_python, 0, dims)[0]
    ws.sliding.s[:] = 1.0
    ws.signals.theta_hat[1, :] = 2.0
    ws.signals.s_integral[:] = 3.0
    ws.rest.coordinates.T[0, 1] = 4.0
    ws.feedback.K_hat[0, 0] = 5.0
    ws.table[-1, -1] = 6.0
    np.testing.assert_array_equal(in_kernel, in_python)
    with pytest.raises(ValueError, match="too small"):
        _mark_in_a_kernel(np.zeros(in_kernel.size - 1), dims)
    hybrid = np.zeros(layout_size(HybridWorkspace, dims))
    _mark_hybrid_in_a_kernel(hybrid, dims)
    ws = carve(HybridWorkspace, np.zeros(hybrid.size), 0, dims)[0]
    assert ws.gains.force_damping.size == 1
    spans = dict((name, (a, b)) for name, a, b in layout_spans(HybridWorkspace, dims))
    assert hybrid[spans["gains.force_damping"][0]] == 7.0
    assert hybrid[spans["matrices.rotation_scratch"][1] - 1] == 8.0
    np.testing.assert_array_equal(hybrid[slice(*spans["settings.scalars"])], 9.0)
    assert np.count_nonzero(hybrid) == 1 + 1 + SCALAR_SETTINGS


CONTROLLER_TYPES = ["afsmc", "smc1", "smc2", "ideal", "hybrid_pid", "impedance"]


@pytest.mark.parametrize("controller_type", CONTROLLER_TYPES)
def test_a_controller_workspace_is_its_declaration(controller_type):
    config, base_dir = load_config(None, [f"controller.type={controller_type}"])
    controller = build_experiment(config, base_dir).controller
    assert controller.workspace.size == layout_size(controller.Workspace, controller.dims)
    assert isinstance(controller.buffers, controller.Workspace)
    leaves = [name for name, _, _ in layout_spans(controller.Workspace, controller.dims)]
    for name in leaves:
        assert np.shares_memory(_leaf(controller.buffers, name), controller.workspace) or not (
            _leaf(controller.buffers, name).size
        ), name


def test_the_nominal_run_works_with_the_jit_off(tmp_path):
    """``NUMBA_DISABLE_JIT=1``: every kernel runs as Python (pdb, coverage), same log."""
    overrides = ["simulation.duration=0.01"]
    out = tmp_path / "nojit"
    process = subprocess.run(
        [sys.executable, "-m", "afsmc_pin.cli", "run", "--no-plots", "--quiet", "--out", str(out),
         "--set", overrides[0]],
        env={**os.environ, "NUMBA_DISABLE_JIT": "1"}, capture_output=True, text=True, timeout=600,
        cwd=PROJECT_ROOT,
    )  # fmt: skip
    assert (out / "log.npz").is_file(), process.stderr
    assert "Traceback" not in process.stderr, process.stderr
    config, base_dir = load_config(None, overrides)
    jitted = run_experiment(config, base_dir, out_dir=tmp_path / "jit", plots=False)
    log, _ = load_log(out / "log.npz")
    assert len(log["t"]) == len(jitted.arrays["t"]) > 5
    for name in ("tau", "q", "F", "s"):
        np.testing.assert_allclose(log[name], jitted.arrays[name], rtol=1e-12, atol=1e-12)
