"""Case and sweep files read safely: size, encoding, YAML errors located by line, keys given
twice and alias bombs refused; where a dotted key is in the file."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from ..errors import CaseError

MAX_FILE_BYTES = 1 << 20  # a case or sweep file is a few hundred bytes; 1 MiB is not a case file
MAX_YAML_NODES = 100_000  # values after aliases are expanded (guards against alias bombs)


def read_yaml(path: Path) -> tuple[Any, yaml.Node | None]:
    """The data and node tree of a YAML file; raises CaseError naming the file (and line)."""
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise CaseError(f"{path}: no such file") from None
    except OSError as exc:  # a folder, no permission, a broken device
        raise CaseError(f"{path}: cannot be read ({exc.__class__.__name__})") from None
    if len(raw) > MAX_FILE_BYTES:
        raise CaseError(f"{path}: larger than {MAX_FILE_BYTES >> 20} MiB, which no case or sweep file is")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise CaseError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        _check_nodes(path, node)
        return yaml.safe_load(text), node
    except CaseError:  # _check_nodes' own message (a CaseError is a ValueError, caught below)
        raise
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f":{mark.line + 1}:{mark.column + 1}" if mark else ""
        raise CaseError(f"{path}{where}: malformed YAML: {exc.problem}") from None
    except yaml.YAMLError as exc:
        raise CaseError(f"{path}: malformed YAML: {exc}") from None
    except RecursionError:
        raise CaseError(f"{path}: malformed YAML: nested too deeply") from None
    except (ValueError, TypeError, OverflowError) as exc:  # PyYAML's constructors, e.g. "!!float abc"
        raise CaseError(f"{path}: malformed YAML: a tagged value cannot be read ({exc})") from None


def _line_column(mark: yaml.Mark) -> str:
    return f"line {mark.line + 1}, column {mark.column + 1}"


def _check_nodes(path: Path, root: yaml.Node | None) -> None:
    """Refuse what PyYAML accepts silently: a key given twice (the last one would win), an
    alias that contains itself, and aliases expanding to more than MAX_YAML_NODES values."""
    sizes: dict[int, int] = {}

    def walk(node, keys: tuple, active: set) -> int:
        if id(node) in sizes:
            return sizes[id(node)]
        if id(node) in active:
            raise CaseError(f"{path}:{node.start_mark.line + 1}: malformed YAML: an alias refers to a value "
                            f"that contains it")
        active.add(id(node))
        size = 1
        if isinstance(node, yaml.MappingNode):
            seen: dict[str, yaml.Mark] = {}
            for k, v in node.value:
                name = k.value if isinstance(k, yaml.ScalarNode) else None
                if name is not None and name != "<<":
                    if name in seen:
                        dotted = ".".join(map(str, keys + (name,)))
                        raise CaseError(f"{path}:{k.start_mark.line + 1}: duplicate key '{dotted}' (first given "
                                        f"at {_line_column(seen[name])}, again at {_line_column(k.start_mark)}); "
                                        f"give it once")
                    seen[name] = k.start_mark
                size += walk(k, keys, active) + walk(v, keys + (name,), active)
        elif isinstance(node, yaml.SequenceNode):
            for i, v in enumerate(node.value):
                size += walk(v, keys + (i,), active)
        active.discard(id(node))
        sizes[id(node)] = size
        if size > MAX_YAML_NODES:
            raise CaseError(f"{path}:{node.start_mark.line + 1}: YAML aliases (*name) expand this value to more than "
                            f"{MAX_YAML_NODES} values, the limit that stops alias bombs; write the values out or use "
                            f"fewer aliases")
        return size

    if root is not None:
        walk(root, (), set())


def locate(node: yaml.Node | None, loc: tuple) -> str:
    """':line' of the deepest YAML node along ``loc`` (the key itself when it exists)."""
    line = None
    for part in loc:
        if isinstance(node, yaml.MappingNode):
            for k, v in node.value:
                if k.value == str(part):
                    line, node = k.start_mark.line + 1, v
                    break
            else:
                break
        elif isinstance(node, yaml.SequenceNode) and isinstance(part, int) and part < len(node.value):
            node = node.value[part]
            line = node.start_mark.line + 1
        else:
            break
    return f":{line}" if line else ""
