"""Every compiled contact law has its own ``LAW_KIND`` and the dispatch runs it.

A compiled law's module declares ``LAW_KIND`` and its kernel ``<module>_law``
(``docs/developer/adding_a_contact_law.md``); the one dispatch,
:func:`afsmc_pin.contacts.compiled_contact.normal_force`, must have a branch for it: a law
without one would silently run as a linear spring.
"""

from __future__ import annotations

import importlib
import pkgutil
from types import ModuleType

import numpy as np
import pytest

import afsmc_pin.contacts
from afsmc_pin.contacts.compiled_contact import normal_force
from afsmc_pin.contacts.compiled_law import PRESCRIBED, law_parameters


def law_modules() -> list[ModuleType]:
    """The modules of ``afsmc_pin.contacts`` that declare a compiled law (a ``LAW_KIND``)."""
    modules = [
        importlib.import_module(f"afsmc_pin.contacts.{info.name}")
        for info in pkgutil.iter_modules(afsmc_pin.contacts.__path__)
    ]
    return [module for module in modules if isinstance(getattr(module, "LAW_KIND", None), int)]


def test_the_built_in_laws_are_found() -> None:
    names = {module.__name__.rpartition(".")[2] for module in law_modules()}
    assert {"linear_spring", "kelvin_voigt", "hunt_crossley"} <= names


def test_every_law_has_its_own_kind() -> None:
    kinds = [module.LAW_KIND for module in law_modules()]
    assert len(set(kinds)) == len(kinds), kinds
    assert PRESCRIBED not in kinds


@pytest.mark.parametrize("module", law_modules(), ids=lambda module: module.__name__)
def test_the_dispatch_runs_each_law(module: ModuleType) -> None:
    law = getattr(module, module.__name__.rpartition(".")[2] + "_law")
    values = (1300.0, 70.0, 1.2)
    for penetration, rate in ((0.01, 0.2), (0.003, -0.5)):
        expected = law(np.array(values), penetration, rate)
        assert normal_force(law_parameters(module.LAW_KIND, values), penetration, rate) == expected
