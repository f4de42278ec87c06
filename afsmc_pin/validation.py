"""Strict validation helpers: pydantic errors become one-line :class:`ConfigError` s.

An error quotes what it found only briefly (:func:`short_repr`: a few elements, a few dozen
characters), and names a key only if it looks like one (:func:`shown_key`): a file given by
mistake (``base: /etc/shadow``) is not echoed line by line into a terminal or a log.
"""

from __future__ import annotations

import re
import reprlib
from collections.abc import Mapping
from typing import Any, TypeVar, cast

import numpy as np
import pydantic

from afsmc_pin.exceptions import ConfigError

ModelT = TypeVar("ModelT", bound=pydantic.BaseModel)

_SHORT = reprlib.Repr()
_SHORT.maxstring = _SHORT.maxother = 60
_SHORT.maxlist = _SHORT.maxtuple = _SHORT.maxset = 8
_SHORT.maxdict = 4
_SHORT.maxlevel = 3
#: A config key as errors show it: a (dotted) name, at most 128 characters.
_KEY = re.compile(r"[A-Za-z_][\w\-.]{0,127}|\d{1,6}", re.ASCII)


def short_repr(value: Any) -> str:
    """``repr(value)`` cut short: at most 8 elements per level, 3 levels, 60 characters.

    On one line: NumPy's repr of an array wraps its rows, and an error is one line.
    """
    return " ".join(_SHORT.repr(value).split())


def shown_key(part: Any) -> str:
    """One part of a key path as an error shows it: itself if it is a name, else a mark."""
    text = str(part)
    return text if _KEY.fullmatch(text) else "<a key that is not a name>"


class StrictModel(pydantic.BaseModel):
    """Base of every config section: unknown keys are errors, values are not coerced silently.

    Every float of every section must be finite: ``.inf`` and ``.nan`` are input errors
    (``allow_inf_nan=False``), known before the first step.
    """

    model_config = pydantic.ConfigDict(
        extra="forbid", frozen=True, populate_by_name=True, allow_inf_nan=False
    )


def config_error_from_pydantic(error: pydantic.ValidationError, prefix: str = "") -> ConfigError:
    """Turn the first error of a pydantic ValidationError into a ConfigError naming the key."""
    errors = error.errors()
    # A misspelled key also makes its correct spelling "missing": report the misspelling.
    first = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
    loc = first["loc"]
    tag = next((i for i, part in enumerate(loc) if _is_union_tag(part)), None)
    if tag is not None:
        # A union (``float | dict[str, float]``) fails in every branch: report the branch
        # that got furthest into the value, without pydantic's branch names in the key.
        branches = [e for e in errors if e["loc"][:tag] == loc[:tag] and len(e["loc"]) > tag]
        first = max(branches, key=lambda e: len(e["loc"]))
    path = ".".join(shown_key(part) for part in first["loc"] if not _is_union_tag(part))
    key = ".".join(part for part in (prefix, path) if part)
    if first["type"] == "missing" and first["loc"] and isinstance(first["loc"][-1], int):
        # A fixed-length tuple given too few entries: pydantic reports each missing index.
        parent_loc = first["loc"][:-1]
        missing = [
            cast(int, e["loc"][-1])
            for e in errors
            if e["type"] == "missing" and e["loc"][:-1] == parent_loc
        ]
        given, needed = min(missing), max(missing) + 1
        return ConfigError(key.rpartition(".")[0], f"has {given} entries, {needed} needed")
    if first["type"] == "extra_forbidden":
        message = "unknown key"
        parent = key.rpartition(".")[0]
        fields = _fields_at(error, first["loc"][:-1])
        if fields:
            message += f" (allowed in '{parent or 'top level'}': {', '.join(fields)})"
    else:
        value = first.get("input")
        message = f"{first['msg']} (got {short_repr(value)})" if "input" in first else first["msg"]
    return ConfigError(key, message)


_UNION_TAG = re.compile(r"(float|int|str|bool|none|(list|dict|tuple|set)\[.*\])")


def _is_union_tag(part: Any) -> bool:
    """Whether ``part`` of a pydantic error location names a union branch, not a key."""
    return isinstance(part, str) and _UNION_TAG.fullmatch(part) is not None


def _fields_at(error: pydantic.ValidationError, loc: tuple[Any, ...]) -> list[str]:
    """Allowed field names of the model at ``loc`` inside the model that failed, if known."""
    model = getattr(error, "_afsmc_model", None)
    for part in loc:
        if model is None or not isinstance(part, str) or part not in model.model_fields:
            return []
        annotation = model.model_fields[part].annotation
        model = annotation if isinstance(annotation, type) else _model_in(annotation)
    if model is None:
        return []
    return [field.alias or name for name, field in model.model_fields.items()]


def _model_in(annotation: Any) -> type[pydantic.BaseModel] | None:
    """The pydantic model inside an Optional/Union annotation, if any."""
    for arg in getattr(annotation, "__args__", ()):
        if isinstance(arg, type) and issubclass(arg, pydantic.BaseModel):
            return arg
    return None


def validate(model: type[ModelT], data: Any, prefix: str = "") -> ModelT:
    """Validate ``data`` against ``model``; raise ConfigError naming the offending key."""
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise ConfigError(
            prefix, f"expected a mapping, got {type(data).__name__} {short_repr(data)}"
        )
    try:
        return model.model_validate(dict(data))
    except pydantic.ValidationError as error:
        error._afsmc_model = model  # type: ignore[attr-defined]
        raise config_error_from_pydantic(error, prefix) from None


def as_vector(value: Any, size: int, key: str, name: str = "value") -> np.ndarray:
    """A float vector of length ``size``; a scalar is broadcast. Raises ConfigError otherwise."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(
            key, f"{name} must be a number or a list of numbers (got {short_repr(value)})"
        ) from None
    if array.ndim == 0:
        array = np.full(size, float(array))
    if array.ndim != 1:
        raise ConfigError(key, f"{name} must be a scalar or a vector, got shape {array.shape}")
    if array.size != size:
        raise ConfigError(
            key, f"{name} has {array.size} entries, {size} needed (got {short_repr(value)})"
        )
    if not np.all(np.isfinite(array)):
        raise ConfigError(key, f"{name} must be finite (got {short_repr(value)})")
    return array
