"""Entry-point registry: every plugin, the built-ins included, is found here by group and name.

The core never imports a plugin module directly; it asks ``get(group, name)``. A name can be
unusable in three ways, each an :class:`UnknownPlugin` so that callers turn all three into one
bad-input message: no distribution registers it (with a 'did you mean' suggestion), its entry
point is broken (:class:`BrokenPlugin`: the import fails, the module raises, or the object is not
what its group's contract in :mod:`sphflow.plugin` describes), or two entry points register it
(:class:`PluginClash`: sphflow never picks one silently). An installed plugin is loaded only when
a caller asks for it, so a broken one costs nothing to a run that does not name it; ``names``
leaves it out with a :class:`PluginWarning`, and ``all_plugins`` lists it with its reason.
"""
from __future__ import annotations

import dataclasses
import difflib
import typing
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache
import re
from importlib.metadata import Distribution, EntryPoint, distributions

from .terms import TERMS

GROUPS = {t.kind: t.group for t in TERMS}
# What each group's registered object must be: an instance of a sphflow.plugin dataclass, an
# object with every member of a protocol, or (integrators, which sphflow instantiates per run)
# a class with them (sphflow/model/terms.py).
CONTRACTS: dict[str, type] = {t.kind: t.contract for t in TERMS}
REGISTERED_AS_CLASS = {t.kind for t in TERMS if t.as_class}


class PluginWarning(UserWarning):
    """An installed plugin is left out because it is broken, or a distribution's entry points
    could not all be read."""


class UnknownPlugin(LookupError):
    """No usable plugin of that name; the base of the other two ways a name can be unusable."""

    def __init__(self, kind: str, name: str, installed: list[str], *, message: str | None = None):
        self.kind, self.name, self.installed = kind, name, installed
        if message is None:
            close = difflib.get_close_matches(name, installed, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            listing = ", ".join(installed) if installed else "none installed"
            message = f"unknown {kind} '{name}'{hint}; installed: {listing}"
        super().__init__(message)


class BrokenPlugin(UnknownPlugin):
    """The name is registered once, but its entry point does not give a usable plugin."""

    def __init__(self, plugin: PluginInfo):
        self.plugin = plugin
        super().__init__(plugin.kind, plugin.name, [], message=f"{plugin.kind} '{plugin.name}' "
                         f"({plugin.provenance}) is installed but broken: {plugin.problem}")


class PluginClash(UnknownPlugin):
    """Two or more entry points register the same name in one group."""

    def __init__(self, rivals: list[PluginInfo]):
        self.rivals = rivals
        kind, name = rivals[0].kind, rivals[0].name
        listing = "; ".join(p.provenance for p in rivals)
        super().__init__(kind, name, [], message=f"{kind} '{name}' is registered {len(rivals)} times in "
                         f"{rivals[0].group}: {listing}; uninstall or rename all but one")


@dataclass(frozen=True)
class PluginInfo:
    kind: str
    group: str
    name: str
    target: str  # "module:attribute"
    distribution: str
    version: str
    problem: str = ""  # why its entry point gives no usable plugin; "" if it does
    rivals: tuple[str, ...] = ()  # the provenance of the other registrations of the same name

    @property
    def provenance(self) -> str:
        return f"{self.distribution} {self.version}, {self.target}"

    @property
    def status(self) -> str:
        """ "ok", or what makes the name unusable: "clash with ..." and/or "broken: ..." """
        reasons = ([f"clash with {' and '.join(self.rivals)}"] if self.rivals else []) + \
                  ([f"broken: {self.problem}"] if self.problem else [])
        return "; ".join(reasons) or "ok"


@dataclass(frozen=True)
class _Entry:
    """One registration: what identifies it (distribution and target), and how to load it."""

    distribution: str
    version: str
    target: str
    entry_point: EntryPoint = field(compare=False)


def _entry_points_file(dist: Distribution) -> str:
    folder = getattr(dist, "_path", None)  # PathDistribution's dist-info folder; other finders have none
    return str(folder / "entry_points.txt") if folder is not None else "its entry_points.txt"


def _unreadable_lines(text: str) -> list[str]:
    """The lines of an entry_points.txt that are neither a [group] header, nor name = target
    under one: importlib.metadata skips what they register without a word."""
    bad, in_group = [], False
    for number, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line or line.startswith(("#", ";")):
            continue
        if re.fullmatch(r"\[[^\[\]]+\]", line):
            in_group = True
        elif not (in_group and re.fullmatch(r"[^=\s][^=]*=\s*\S.*", line)):
            bad.append(f"line {number} {line!r}")
    return bad


def _warn_entry_points(dist: Distribution, problem: str) -> None:
    warnings.warn(f"sphflow: distribution {dist.name} {dist.version}: {_entry_points_file(dist)}: {problem}",
                  PluginWarning, stacklevel=4)


def _read_entry_points(dist: Distribution) -> tuple[EntryPoint, ...]:
    """A distribution's entry points; a malformed entry_points.txt warns, naming the
    distribution, the file and what is wrong, and gives what could be read of it."""
    try:
        text = dist.read_text("entry_points.txt")
        if text is None:
            return ()
        bad = _unreadable_lines(text)
        if bad:
            _warn_entry_points(dist, f"{', '.join(bad)} not read (a line is '[group]' or 'name = module:attribute' "
                                     "under a group); the plugins it registers there are left out")
        return tuple(dist.entry_points)
    except Exception as exc:  # not UTF-8, a line importlib.metadata cannot split: none of its entry points
        _warn_entry_points(dist, f"cannot be read ({_first_line(exc)}); all its plugins are left out")
        return ()


@lru_cache(maxsize=None)
def _all_entry_points() -> tuple[EntryPoint, ...]:
    """The entry points of every installed distribution, each distribution once: the first on
    the path, as importlib.metadata.entry_points does."""
    found, seen = [], set()
    for dist in distributions():
        name = re.sub(r"[-_.]+", "-", dist.metadata["Name"] or "").lower()
        if name not in seen:
            seen.add(name)
            found += _read_entry_points(dist)
    return tuple(found)


@lru_cache(maxsize=None)
def _entries(group: str) -> dict[str, tuple[_Entry, ...]]:
    """Every name of a group with its distinct registrations, in discovery order. The same
    (distribution, target) seen twice (a distribution found on two paths, a line written twice)
    is one registration, not a clash."""
    found: dict[str, dict[_Entry, None]] = {}
    for ep in (ep for ep in _all_entry_points() if ep.group == group):
        dist = ep.dist
        entry = _Entry(dist.name if dist else "?", dist.version if dist else "?", ep.value, ep)
        found.setdefault(ep.name, {})[entry] = None
    return {name: tuple(entries) for name, entries in found.items()}


def _members(protocol: type) -> tuple[list[str], list[str]]:
    """(attributes, methods) a protocol declares, dunders aside."""
    attributes, methods = [], []
    for cls in reversed(protocol.__mro__[:-1]):
        if cls is typing.Protocol or cls is typing.Generic:
            continue
        attributes += [a for a in vars(cls).get("__annotations__", {}) if not a.startswith("_")]
        methods += [m for m, v in vars(cls).items() if callable(v) and not m.startswith("_")]
    return attributes, methods


@lru_cache(maxsize=None)
def _callable_fields(description: type) -> list[str]:
    """Fields of a plugin dataclass that must hold a function."""
    hints = typing.get_type_hints(description)
    return [f.name for f in dataclasses.fields(description) if typing.get_origin(hints[f.name]) is Callable]


def contract_problem(kind: str, obj) -> str:
    """Why ``obj`` does not meet the contract of ``kind`` ("" if it does): a small structural
    check, the members only; the conformance kit in sphflow.testing checks the behaviour."""
    description = CONTRACTS.get(kind)
    if description is None:
        return ""
    if dataclasses.is_dataclass(description):
        if not isinstance(obj, description):
            return f"the object is a {type(obj).__name__}, not a sphflow.plugin.{description.__name__}"
        required, functions = [], _callable_fields(description)
    else:
        if kind in REGISTERED_AS_CLASS and not isinstance(obj, type):
            return f"the object is a {type(obj).__name__} instance, not a class ({description.__name__})"
        required, functions = _members(description)
    missing = [m for m in required + functions if not hasattr(obj, m)]
    if missing:
        return f"the {type(obj).__name__} has no {', '.join(missing)} ({description.__name__})"
    uncallable = [m for m in functions if not callable(getattr(obj, m))]
    if uncallable:
        return f"{', '.join(uncallable)} of the {type(obj).__name__} is not callable ({description.__name__})"
    return ""


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0]}" if text else type(exc).__name__


@lru_cache(maxsize=None)
def _load(kind: str, name: str, entry: _Entry) -> tuple[object, PluginInfo]:
    """(object or None, its info with the reason it is broken): each registration loads once."""
    obj, problem = None, ""
    try:
        obj = entry.entry_point.load()
    except (Exception, SystemExit) as exc:  # a plugin's import may raise anything, even sys.exit; a Ctrl-C goes on
        problem = f"loading it raised {_first_line(exc)}"
    else:
        problem = contract_problem(kind, obj)
    return obj, _describe(kind, name, entry, problem)


def _describe(kind: str, name: str, entry: _Entry, problem: str = "") -> PluginInfo:
    return PluginInfo(kind=kind, group=GROUPS[kind], name=name, target=entry.target,
                      distribution=entry.distribution, version=entry.version, problem=problem)


@lru_cache(maxsize=None)
def _warn_left_out(plugin: PluginInfo) -> None:
    """Once per process: the plugin is left out of a listing of usable names."""
    warnings.warn(f"sphflow left out the {plugin.kind} plugin '{plugin.name}' ({plugin.group}) of distribution "
                  f"{plugin.distribution} {plugin.version}: {plugin.problem}", PluginWarning, stacklevel=3)


def _resolve(kind: str, name: str) -> tuple[object, PluginInfo]:
    """(object, info) of the one registration of ``name``; UnknownPlugin or PluginClash if it
    has none or several. The object is None, and info.problem says why, if it is broken."""
    entries = _entries(GROUPS[kind]).get(name, ())
    if not entries:
        raise UnknownPlugin(kind, name, names(kind))
    if len(entries) > 1:
        raise PluginClash([_describe(kind, name, e) for e in entries])
    return _load(kind, name, entries[0])


def names(kind: str) -> list[str]:
    """The usable plugins of a kind: registered once and loading as their contract says. Each
    left out for being broken warns once (a PluginWarning); a clash is left out for ``get`` to report."""
    usable = []
    for name, entries in _entries(GROUPS[kind]).items():
        if len(entries) > 1:
            continue
        _, plugin = _load(kind, name, entries[0])
        if plugin.problem:
            _warn_left_out(plugin)
        else:
            usable.append(name)
    return sorted(usable)


@lru_cache(maxsize=None)
def get(kind: str, name: str):
    """The plugin object registered as ``name`` in the group of ``kind``."""
    obj, plugin = _resolve(kind, name)
    if plugin.problem:
        raise BrokenPlugin(plugin)
    return obj


def info(kind: str, name: str) -> PluginInfo:
    """Where ``name`` comes from; ``problem`` says why it is broken, if it is."""
    return _resolve(kind, name)[1]


def all_plugins() -> list[PluginInfo]:
    """Every registration of every group by group and name, each with its status (a clash is
    shown on every one of its registrations)."""
    listing = []
    for kind, group in GROUPS.items():
        for name, entries in sorted(_entries(group).items()):
            plugins = [_load(kind, name, e)[1] for e in entries]
            if len(plugins) > 1:
                plugins = [dataclasses.replace(p, rivals=tuple(r.provenance for r in plugins if r is not p))
                           for p in plugins]
            listing += plugins
    return listing


def refresh() -> None:
    """Forget what was discovered and loaded, e.g. after a distribution was installed in this process."""
    for cached in (_all_entry_points, _entries, _load, _warn_left_out, get):  # _callable_fields depends on sphflow.plugin only
        cached.cache_clear()
