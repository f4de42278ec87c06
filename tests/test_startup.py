"""The CLI builds its parser (``afsmc-pin --help``) without importing anything heavy."""

from __future__ import annotations

import json
import subprocess
import sys

#: Packages a command may need but the parser must not load.
HEAVY = (
    "numpy",
    "numba",
    "matplotlib",
    "meshcat",
    "pinocchio",
    "pydantic",
    "yaml",
    "tqdm",
    "pandas",
)


def test_building_the_parser_imports_no_heavy_package() -> None:
    code = (
        "import json, sys; from afsmc_pin.cli import build_parser; build_parser(); "
        "print(json.dumps(sorted({m.split('.')[0] for m in sys.modules})))"
    )
    loaded = json.loads(subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout)  # fmt: skip
    assert not set(HEAVY) & set(loaded), sorted(set(HEAVY) & set(loaded))
