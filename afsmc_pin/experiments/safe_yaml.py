"""Reading YAML safely: plain data only, unique keys, bounded size, depth and alias expansion.

Every config, sweep and study file and every ``--set`` value goes through
:func:`load_yaml_text` (or :func:`read_yaml` for a file): a duplicated key, an alias bomb or
a file that is not UTF-8 text is a one-line :class:`~afsmc_pin.exceptions.ConfigError`,
never a traceback, and never quotes the file's content.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from afsmc_pin.exceptions import ConfigError

#: Largest YAML document read (a config, sweep or study file, an override) [bytes].
MAX_YAML_BYTES = 1 << 20
#: Most nodes a YAML document may stand for once its aliases are expanded (a document of
#: MAX_YAML_BYTES without aliases has fewer): an alias bomb ("billion laughs") is refused.
MAX_YAML_NODES = 1_000_000
#: Deepest nesting of ``[`` and ``{`` (PyYAML's scanner slows quadratically with it).
MAX_YAML_FLOW_DEPTH = 64


class YamlLimitError(yaml.YAMLError):
    """A YAML document is larger, deeper or expands to more nodes than allowed."""


class UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader (no Python objects) that rejects a key given twice in a mapping.

    The plain loaders keep the last value silently: a duplicated ``stiffness`` would run with
    whichever came last. Flow collections nest at most :data:`MAX_YAML_FLOW_DEPTH` deep.
    """

    def fetch_flow_collection_start(self, TokenClass: Any) -> None:  # noqa: N803 (PyYAML's)
        """``[`` or ``{``: refused beyond :data:`MAX_YAML_FLOW_DEPTH` levels."""
        if self.flow_level >= MAX_YAML_FLOW_DEPTH:
            raise YamlLimitError(f"it nests more than {MAX_YAML_FLOW_DEPTH} levels of [ or {{")
        super().fetch_flow_collection_start(TokenClass)

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        """A mapping; a duplicate key is a :class:`yaml.constructor.ConstructorError`."""
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if isinstance(key, list | dict):
                continue  # unhashable: the base loader reports it
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key '{key}'", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def _expanded_nodes(root: yaml.Node) -> int:
    """How many nodes ``root`` stands for with its aliases expanded (stops past the limit).

    An alias is the very node object it names, so each distinct node is counted once
    (memoised): an alias bomb's billions of nodes are measured in a few hundred steps.
    """
    sizes: dict[int, int] = {}
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    on_path: set[int] = set()
    while stack:
        node, children_done = stack.pop()
        if id(node) in sizes:
            continue
        children: list[yaml.Node] = []
        if isinstance(node, yaml.SequenceNode):
            children = list(node.value)
        elif isinstance(node, yaml.MappingNode):
            children = [item for pair in node.value for item in pair]
        if not children_done:
            if id(node) in on_path:
                raise YamlLimitError("an alias refers to the node that contains it")
            on_path.add(id(node))
            stack.append((node, True))
            stack.extend((child, False) for child in children if id(child) not in sizes)
            continue
        on_path.discard(id(node))
        size = 1 + sum(sizes.get(id(child), 0) for child in children)
        if size > MAX_YAML_NODES:
            raise YamlLimitError(
                f"its aliases expand it to more than {MAX_YAML_NODES} nodes (an alias bomb?)"
            )
        sizes[id(node)] = size
    return sizes.get(id(root), 0)


def load_yaml_text(text: str) -> Any:
    """Parse YAML with :class:`UniqueKeyLoader` (safe: plain data only, unique keys).

    Bounded before anything is built: at most :data:`MAX_YAML_BYTES` of text and
    :data:`MAX_YAML_NODES` nodes with aliases expanded; a violation is a
    :class:`YamlLimitError` (a :class:`yaml.YAMLError`), raised within milliseconds.
    """
    if len(text) > MAX_YAML_BYTES:
        raise YamlLimitError(f"it is longer than {MAX_YAML_BYTES} bytes")
    loader = UniqueKeyLoader(text)
    try:
        try:
            node = loader.get_single_node()
        except RecursionError:
            raise YamlLimitError("it is nested too deeply") from None
        if node is None:
            return None
        _expanded_nodes(node)
        return loader.construct_document(node)
    finally:
        loader.dispose()


def read_yaml(path: Path) -> dict[str, Any]:
    """Read a YAML mapping; a missing, malformed or oversized file is a ConfigError.

    The error never quotes the file's content (a file given by mistake may be a secret):
    it names the file, the line, and what is wrong.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError("config", f"file '{path}' does not exist")
    try:
        with path.open("rb") as stream:
            raw = stream.read(MAX_YAML_BYTES + 1)
    except OSError as error:
        raise ConfigError("config", f"cannot read '{path}': {error.strerror}") from None
    if len(raw) > MAX_YAML_BYTES:
        raise ConfigError(
            "config", f"'{path}' is larger than {MAX_YAML_BYTES} bytes: not a config file"
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ConfigError(
            "config", f"'{path}' is not UTF-8 text (byte {error.start}): give a YAML file"
        ) from None
    try:
        data = load_yaml_text(text)
    except YamlLimitError as error:
        raise ConfigError("config", f"'{path}' is refused: {error}") from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        problem = getattr(error, "problem", None)
        detail = f": {problem}" if problem and "duplicate" in problem else ""
        raise ConfigError("config", f"'{path}' is not valid YAML{where}{detail}") from None
    if not isinstance(data, Mapping):
        raise ConfigError("config", f"'{path}' must hold a mapping, got {type(data).__name__}")
    return dict(data)
