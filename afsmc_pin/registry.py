"""Name → class registries for plugins (contact models, controllers, references, surfaces).

A plugin registers under a short name; a user's own class can be named in YAML as
``package.module:Class`` and gets the same validation as a built-in one.
"""

from __future__ import annotations

import importlib
import re
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from typing import Any, ClassVar, Generic, TypeVar

from afsmc_pin.exceptions import ConfigError, UnknownPluginError
from afsmc_pin.validation import StrictModel, validate

T = TypeVar("T", bound=type)

#: ``package.module:Class``: an absolute dotted module path and a class name (identifiers).
PLUGIN_PATH = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*:[A-Za-z_]\w*", re.ASCII)


class PluginImportRefused(ConfigError):
    """A config names a ``package.module:Class`` plugin where importing code is not allowed."""


class Registry(Generic[T]):
    """A registry of plugin classes of one kind.

    Parameters
    ----------
    kind : human name of the plugin kind, used in error messages (e.g. ``"contact model"``).
    base : the class every plugin must derive from.
    """

    def __init__(self, kind: str, base: type) -> None:
        self.kind = kind
        self.base = base
        self._classes: dict[str, T] = {}

    def register(self, name: str) -> Callable[[T], T]:
        """Class decorator registering ``cls`` under ``name``."""

        def decorator(cls: T) -> T:
            if name in self._classes and self._classes[name] is not cls:
                raise ValueError(f"{self.kind} '{name}' is already registered")
            self._classes[name] = cls
            cls.registered_name = name  # type: ignore[attr-defined]
            return cls

        return decorator

    def names(self) -> list[str]:
        """Names of the registered plugins, sorted."""
        return sorted(self._classes)

    def get(self, name: str, key: str = "", allow_import: bool = True) -> T:
        """Return the class registered under ``name`` or importable as ``package.module:Class``.

        Importing a module runs its code: a config that names ``package.module:Class`` runs
        code as a Python file would. The name is checked to be an absolute dotted module
        path and a class name (:data:`PLUGIN_PATH`) before anything is imported.

        Parameters
        ----------
        name : registered name, or ``package.module:Class``.
        key : config key the name came from, for the error message.
        allow_import : if False, a ``package.module:Class`` name is refused
            (:class:`PluginImportRefused`) without importing anything.

        Raises
        ------
        UnknownPluginError
            If the name is neither registered nor importable, or the class does not derive
            from the registry's base class.
        ConfigError
            If a name with ``:`` is not of the form ``package.module:Class``.
        """
        if name in self._classes:
            return self._classes[name]
        if ":" in name:
            if PLUGIN_PATH.fullmatch(name) is None:
                raise ConfigError(
                    key or self.kind,
                    f"'{name}' is not a plugin path: give 'package.module:Class' with an "
                    "absolute module path of identifiers (no leading '.', no spaces)",
                )
            if not allow_import:
                raise PluginImportRefused(
                    key or self.kind,
                    f"names the plugin '{name}', which would import and run code; pass "
                    "--trust-plugins if you trust where this file came from",
                )
            module_name, _, class_name = name.partition(":")
            try:
                module = importlib.import_module(module_name)
                cls = getattr(module, class_name)
            except (ImportError, AttributeError):
                raise UnknownPluginError(self.kind, name, self.names(), key) from None
            if not (isinstance(cls, type) and issubclass(cls, self.base)):
                raise UnknownPluginError(self.kind, name, self.names(), key)
            return cls  # type: ignore[return-value]
        raise UnknownPluginError(self.kind, name, self.names(), key)


class NoParams(StrictModel):
    """A plugin without parameters."""


class Plugin(ABC):
    """Base of plugin classes configured from a YAML section ``{type: name, **params}``.

    A subclass declares its parameters as a :class:`StrictModel` class attribute ``Params``
    (usually a nested class) and builds itself from them in :meth:`from_params`.
    """

    registered_name: ClassVar[str] = ""
    Params: ClassVar[type[StrictModel]] = NoParams

    @classmethod
    @abstractmethod
    def from_params(cls, params: Any, **context: Any) -> Any:
        """Build the plugin from its validated parameters and the experiment context."""


def build_plugin(
    registry: Registry[Any], section: Any, key: str, allow_import: bool = True, **context: Any
) -> Any:
    """Validate a ``{type: name, **params}`` section and build the plugin it names.

    Parameters
    ----------
    registry : registry to look ``type`` up in.
    section : the config mapping.
    key : dotted config path of the section, for error messages.
    allow_import : whether a ``package.module:Class`` type may be imported (see
        :meth:`Registry.get`).
    context : objects the plugin needs (robot, surface, ...), passed to ``from_params``.
    """
    if not isinstance(section, Mapping) or "type" not in section:
        raise ConfigError(key, f"expected a mapping with a 'type' key, got {section!r}")
    params = dict(section)
    name = params.pop("type")
    cls = registry.get(str(name), f"{key}.type", allow_import)
    validated = validate(cls.Params, params, key)
    return cls.from_params(validated, **context)
