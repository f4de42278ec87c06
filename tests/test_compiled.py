"""The kernels' disk cache: one directory per module, stamped by the module and its imports."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import numba
import numpy as np

from afsmc_pin.compiled import (
    PACKAGE,
    KernelCacheLocator,
    cache_root,
    module_dependencies,
    module_stamp,
)
from afsmc_pin.workspace import matrix_part


def _copy_package(tmp_path):
    package = tmp_path / "afsmc_pin"
    shutil.copytree(PACKAGE, package, ignore=shutil.ignore_patterns("__pycache__"))
    return package


def test_an_edit_recompiles_the_edited_module_and_its_dependents_only(tmp_path):
    package = _copy_package(tmp_path)
    afsmc = package / "controllers" / "sliding_mode" / "afsmc.py"
    plant = package / "simulation" / "pinocchio_plant.py"
    callee = package / "controllers" / "sliding_mode" / "sliding_surface.py"
    # afsmc's kernels call sliding_surface's through sliding_mode (a kernel module).
    assert callee in module_dependencies(afsmc, package)
    assert callee not in module_dependencies(plant, package)
    before = {path: module_stamp(path, package) for path in (afsmc, plant, callee)}
    callee.write_text(callee.read_text().replace("2.0 * lam", "2.0 * lam * 1.0"))
    after = {path: module_stamp(path, package) for path in (afsmc, plant, callee)}
    assert after[callee] != before[callee]
    assert after[afsmc] != before[afsmc]
    assert after[plant] == before[plant]


def test_docstrings_comments_and_file_times_recompile_nothing(tmp_path):
    package = _copy_package(tmp_path)
    afsmc = package / "controllers" / "sliding_mode" / "afsmc.py"
    callee = package / "controllers" / "sliding_mode" / "sliding_surface.py"
    before = module_stamp(afsmc, package)
    text = callee.read_text()
    callee.write_text(text.replace('"""', '"""A new first line. ', 1) + "# a comment\n")
    os.utime(afsmc, (1.0, 1.0))
    assert module_stamp(afsmc, package) == before
    # A constant of a plain module a kernel module imports is part of the stamp.
    gains = package / "controllers" / "gains" / "model_gains.py"
    assert gains in module_dependencies(afsmc, package)
    gains.write_text(gains.read_text() + "\nNEW_CONSTANT = 1.0\n")
    assert module_stamp(afsmc, package) != before


def test_package_kernels_are_cached_per_module_under_the_cache_root():
    from afsmc_pin.controllers.sliding_mode import sliding_surface

    cache = sliding_surface.sliding_surface._cache
    assert isinstance(cache._impl.locator, KernelCacheLocator)
    stamp = module_stamp(PACKAGE / "controllers" / "sliding_mode" / "sliding_surface.py")
    directory = cache_root() / "controllers" / "sliding_mode" / "sliding_surface" / stamp[:16]
    assert cache.cache_path == str(directory)
    # numba's own cached functions keep numba's locators.
    assert KernelCacheLocator.from_function(np.zeros, numba.__file__) is None


def test_a_layout_called_from_python_gives_numpy_views_of_the_buffer():
    workspace = np.arange(10.0)
    matrix, end = matrix_part(workspace, 2, 2, 3)
    assert isinstance(matrix, np.ndarray) and matrix.shape == (2, 3) and end == 8
    assert np.shares_memory(matrix, workspace)
    np.testing.assert_array_equal(matrix, [[2, 3, 4], [5, 6, 7]])

    @numba.njit
    def inside(buffer):
        part, _ = matrix_part(buffer, 2, 2, 3)
        return part[1, 2]

    assert inside(workspace) == 7.0


#: Compiles (or loads) small_linalg.matvec_add, checks it, prints the seconds it compiled.
_CALL_A_KERNEL = """
import numpy as np
from afsmc_pin.compiled import compile_seconds
from afsmc_pin.controllers.small_linalg import matvec_add
out = np.zeros(2)
matvec_add(np.array([[1.0, 2.0], [3.0, 4.0]]), np.array([1.0, 1.0]), out)
assert out.tolist() == [3.0, 7.0], out
print(compile_seconds())
"""


def _call_a_kernel(cache, prebuilt, **environment):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache), "AFSMC_PIN_PREBUILT_KERNELS": prebuilt}
    env.pop("NUMBA_CPU_NAME", None)
    env.pop("NUMBA_CPU_FEATURES", None)
    result = subprocess.run(
        [sys.executable, "-c", _CALL_A_KERNEL], env={**env, **environment},
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    return float(result.stdout.split()[-1])


def _kernel_indexes(cache):
    return list((cache / "afsmc_pin" / "controllers" / "small_linalg").rglob("*.nbi"))


def test_a_kernel_missing_from_the_cache_loads_from_the_shipped_generic_kernels(tmp_path):
    built, fresh = tmp_path / "built", tmp_path / "fresh"
    assert _call_a_kernel(built, "", NUMBA_CPU_NAME="generic") > 0.0
    shipped = tmp_path / "shipped"
    shutil.copytree(built / "afsmc_pin", shipped)
    assert _call_a_kernel(fresh, str(shipped)) == 0.0  # loaded, not compiled
    assert _kernel_indexes(built) and not _kernel_indexes(fresh)


def test_shipped_kernels_of_this_machines_cpu_are_not_loaded(tmp_path):
    # Only code for the generic CPU is shipped: code for a given CPU may not run on another.
    built, fresh = tmp_path / "built", tmp_path / "fresh"
    _call_a_kernel(built, "")
    shipped = tmp_path / "shipped"
    shutil.copytree(built / "afsmc_pin", shipped)
    assert _call_a_kernel(fresh, str(shipped)) > 0.0
