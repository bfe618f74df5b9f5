"""``--set KEY=VALUE`` overrides: parsed (each key once, no empty value) and set into a case's data."""
from __future__ import annotations

import re
from typing import Any

import yaml

from ..errors import CaseError


def set_path(data: dict, path: list[str], value) -> None:
    """Set ``value`` at ``path`` in a case's data: list items by index, and a plugin given by its
    name alone becomes ``{name: ...}`` so one of its options can be set."""
    node = data
    for part in path[:-1]:
        if isinstance(node, list):
            if not (part.isdigit() and int(part) < len(node)):
                raise CaseError(f"--set {'.'.join(path)}: '{part}' is not an index of that list (0..{len(node) - 1})")
            key = int(part)
        else:
            key = part
        child = node[key] if isinstance(node, list) else node.get(key)
        if isinstance(child, str):  # "morris" -> {"name": "morris"} to set one of its options
            child = node[key] = {"name": child}
        elif not isinstance(child, (dict, list)):
            child = node[key] = {}
        node = child
    if isinstance(node, list):
        if not (path[-1].isdigit() and int(path[-1]) < len(node)):
            raise CaseError(f"--set {'.'.join(path)}: '{path[-1]}' is not an index of that list (0..{len(node) - 1})")
        node[int(path[-1])] = value
    else:
        node[path[-1]] = value


def parse_overrides(items: list[str]) -> dict[str, Any]:
    """``KEY=VALUE`` strings to a mapping; VALUE is read as a YAML scalar (1e-3, true, morris, null).

    Refused, as each would drop or default a setting without a word: an empty VALUE (null is
    written ``null``), a key given twice, and a key given with one of its parents or children."""
    out, given = {}, {}  # given: key -> the --set item that gave it
    for item in items:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z0-9_]+)*", key):
            raise CaseError(f"--set {item!r}: expected KEY=VALUE with KEY a dotted path such as fluid.nu=0.01")
        if not raw.strip():
            raise CaseError(f"--set {item!r}: the value is empty; to set {key} to null (none), write it out: "
                            f"--set {key}=null")
        _refuse_overlap(key, item, given)
        given[key] = item
        try:
            out[key] = yaml.safe_load(raw)
        except yaml.YAMLError as exc:
            raise CaseError(f"--set {item!r}: the value is not valid YAML ({exc})") from None
    return out


def _refuse_overlap(key: str, item: str, given: dict[str, str]) -> None:
    """CaseError if ``key`` was given before, or a key that holds it or that it holds."""
    for earlier, earlier_item in given.items():
        if earlier == key:
            raise CaseError(f"--set {earlier_item!r} and --set {item!r} both set {key}; give each key once")
        outer, inner = sorted((earlier, key), key=len)
        if inner.startswith(outer + "."):
            raise CaseError(f"--set {earlier_item!r} and --set {item!r} both set {inner} ({outer} holds it); "
                            f"give each key once: either {outer} whole or its keys one by one")
