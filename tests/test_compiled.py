"""The kernels' disk cache is keyed by the source of every kernel module."""

from __future__ import annotations

import shutil

from afsmc_pin.compiled import PACKAGE, cache_directory


def test_editing_any_kernel_module_changes_the_cache_directory(tmp_path):
    package = tmp_path / "afsmc_pin"
    shutil.copytree(PACKAGE, package, ignore=shutil.ignore_patterns("__pycache__"))
    before = cache_directory(package)
    assert before == cache_directory(package)
    # A comment in a module without kernels does not change the key...
    (package / "exceptions.py").write_text((package / "exceptions.py").read_text() + "# x\n")
    assert cache_directory(package) == before
    # ...an edit of a callee in another file than its caller does.
    callee = package / "controllers" / "sliding_surface.py"
    callee.write_text(callee.read_text().replace("2.0 * lam", "2.0 * lam * 1.0"))
    assert cache_directory(package) != before


def test_an_empty_cache_is_reported(tmp_path, monkeypatch):
    import numba

    from afsmc_pin.compiled import cache_is_empty

    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path / "kernels-x"))
    assert cache_is_empty()
    (tmp_path / "kernels-x" / "controllers").mkdir(parents=True)
    (tmp_path / "kernels-x" / "controllers" / "afsmc.afsmc_step-1.py311.nbi").write_bytes(b"")
    assert not cache_is_empty()
