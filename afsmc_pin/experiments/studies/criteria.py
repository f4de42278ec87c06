"""Success criteria of a study: ``metric op value`` over the metrics of one run.

A criterion is a string such as ``status == completed``, ``force_steady_mean_abs_error_N
<= 0.5`` or ``torque_max_abs_Nm[1] < 400`` (a flattened metric name, as in the results
table: ``name[i]`` for the i-th element, 1-based, ``name.key`` for a mapping). The value is
read as YAML. A metric that is missing or undefined (None, NaN: e.g. a settling time never
reached) fails every criterion but ``!=``.
"""

from __future__ import annotations

import math
import operator
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any, cast

import yaml

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.safe_yaml import load_yaml_text

_OPERATORS: dict[str, Callable[[Any, Any], bool]] = {
    "<=": operator.le,
    ">=": operator.ge,
    "==": operator.eq,
    "!=": operator.ne,
    "<": operator.lt,
    ">": operator.gt,
}
_PATTERN = re.compile(r"^\s*(\S+?)\s*(<=|>=|==|!=|<|>)\s*(\S.*?)\s*$")


@dataclass(frozen=True)
class Criterion:
    """One condition a run must meet.

    Attributes
    ----------
    metric : flattened metric name (or ``status``).
    op : one of ``<= >= == != < >``.
    value : the threshold (a number) or the value compared with (e.g. ``completed``).
    """

    metric: str
    op: str
    value: Any

    @classmethod
    def parse(cls, text: str, key: str = "criteria") -> Criterion:
        """Read ``metric op value``; a malformed string is a :class:`ConfigError`."""
        match = _PATTERN.match(str(text))
        if match is None:
            raise ConfigError(
                key, f"'{text}' is not 'metric op value' (op one of {' '.join(_OPERATORS)})"
            )
        metric, op, raw = match.groups()
        try:
            value = load_yaml_text(raw)
        except yaml.YAMLError:
            raise ConfigError(key, f"value '{raw}' of '{text}' is not valid YAML") from None
        if op not in ("==", "!=") and not _is_number(value):
            raise ConfigError(key, f"'{text}': {op} needs a number, got {raw!r}")
        if _is_number(value) and not math.isfinite(value):
            # Every comparison with NaN is false, and one with ±inf is decided in advance.
            raise ConfigError(key, f"'{text}': the value must be a finite number, got {raw!r}")
        return cls(metric, op, value)

    @property
    def text(self) -> str:
        """The criterion as written, e.g. ``force_overshoot_percent <= 20``."""
        return f"{self.metric} {self.op} {self.value}"

    def met(self, row: Mapping[str, Any]) -> bool:
        """Whether the row (flattened metrics) meets the criterion."""
        value = row.get(self.metric)
        if value is None or (isinstance(value, float) and math.isnan(value)):
            return self.op == "!="
        if self.op not in ("==", "!=") and not _is_number(value):
            return False
        return bool(_OPERATORS[self.op](value, self.value))

    def violation(self, row: Mapping[str, Any]) -> float:
        """How far the row is from meeting a numeric criterion, relative to its threshold.

        0 when met; ``inf`` for a missing or non-numeric value; for ``==``/``!=`` 1 when not
        met. Used to rank the worst cases.
        """
        if self.met(row):
            return 0.0
        value = row.get(self.metric)
        if (
            self.op in ("==", "!=")
            or not _is_number(value)
            or not math.isfinite(cast(float, value))
        ):
            return 1.0 if self.op in ("==", "!=") and value is not None else math.inf
        scale = abs(self.value) if self.value else 1.0
        return abs(value - self.value) / scale


def check_metrics(criteria: Iterable[Criterion], known: Iterable[str], key: str) -> None:
    """Every criterion names a known metric, else a :class:`ConfigError` listing them."""
    names = set(known)
    for criterion in criteria:
        if criterion.metric not in names:
            raise ConfigError(
                key,
                f"unknown metric '{criterion.metric}' in '{criterion.text}' "
                f"(metrics: {', '.join(sorted(names))})",
            )


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)
