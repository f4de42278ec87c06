"""How ``pytest -n 2`` shares the suite between its workers (``--dist loadgroup``, pyproject.toml).

- **Groups** (``xdist_group``): the tests of these files share something expensive that each
  worker would otherwise build for itself: the headless Chromium and the viewer's run
  directories (``viz``), the built wheel and its venv (``wheel``), the comparison of every
  controller (``compare``), the quick reproduction (``reproduce``). One worker runs a group.
- **Order** (``--no-loadscope-reorder``: work goes out in this order): long tests that compile
  no kernel first (the docs build, mypy), so that one worker runs them while the other
  compiles the paper's kernels for the viewer group; then the groups; then the rest as
  collected. With ``tests/compile_lock.py`` the second worker to need a kernel loads it.

Without xdist (``pytest``, ``-n 0``) the marks change nothing and the order is the same.
"""

from __future__ import annotations

import pytest

#: Test file → group of tests one worker runs.
GROUPS = {
    "test_viz_browser.py": "viz",
    "test_viz.py": "viz",
    "test_wheel.py": "wheel",
    "test_compare.py": "compare",
    "test_reproduce.py": "reproduce",
}
#: Run first, in this order (test ids without parameters, or whole files).
FIRST = (
    "test_docs_build.py::test_docs_build_without_warnings",
    "test_viz_browser.py",
    "test_viz.py",
    "test_typing.py",
    "test_reproduce.py",
    "test_compare.py",
    "test_wheel.py",
)


def _rank(item: pytest.Item) -> int:
    name = item.nodeid.rsplit("/", 1)[-1].split("[")[0]
    for rank, first in enumerate(FIRST):
        if name == first or name.split("::")[0] == first:
            return rank
    return len(FIRST)


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        group = GROUPS.get(item.path.name)
        if group is not None:
            item.add_marker(pytest.mark.xdist_group(group))
    items.sort(key=_rank)  # stable: the collected order within a rank
