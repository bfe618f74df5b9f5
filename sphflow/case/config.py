"""Case files: pydantic models, safe YAML loading, ``--set`` overrides and located errors.

Everything a user can get wrong in a case is caught here, before anything runs, and reported
as one :class:`CaseError` naming the file, the line, the dotted key and what is allowed.
Plugin names are checked against the installed entry points and plugin options against the
plugin's own options model, so a case can only name plugins that exist. Beyond pydantic: keys
given twice, alias bombs, booleans for numbers, NaN and infinities, and magnitudes outside
1e-30..1e30 are refused, in plugin options too. What needs the scene and the kernel (enough
particles, memory, the number of steps) is checked by :mod:`sphflow.checks`; the
rules are listed in docs/stability.md.
"""
from __future__ import annotations

import difflib
import math
import re
from pathlib import Path
from typing import Annotated, Any

import yaml
from pydantic import (AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, PrivateAttr, ValidationError,
                      model_validator)
from pydantic_core import PydanticCustomError

from ..model import registry
from ..errors import CaseError
from ..model.terms import TERMS

# Every physical number of a case, core or plugin option, is 0 or has a magnitude in
# [SMALLEST, LARGEST]. float64 spans 1e-308..1e308, and the right-hand side multiplies about ten
# input-derived factors (the kernel gradient's h^-(dim+2), an energy's rho A0^2 L^4, the pressure
# c0^2 (rho - rho0)): with each factor inside 1e-30..1e30 no such product over- or underflows.
SMALLEST, LARGEST = 1e-30, 1e30
MAX_FILE_BYTES = 1 << 20  # a case or sweep file is a few hundred bytes; 1 MiB is not a case file
MAX_YAML_NODES = 100_000  # values after aliases are expanded (guards against alias bombs)
MAX_MESSAGE_LINES = 8  # a message lists at most this many problems, then counts the rest


def _not_bool(value):
    """YAML reads yes/no/true/false as booleans; pydantic would take them as 1 and 0."""
    if isinstance(value, bool):
        raise PydanticCustomError("number_type", "Input should be a number, not a boolean")
    return value


def _in_range(value: float) -> float:
    if value != 0 and not SMALLEST <= abs(value) <= LARGEST:
        raise PydanticCustomError("number_range",
                                  f"Input should be 0 or of magnitude between {SMALLEST:g} and {LARGEST:g}")
    return value


Real = Annotated[float, BeforeValidator(_not_bool), AfterValidator(_in_range)]
Count = Annotated[int, BeforeValidator(_not_bool)]


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class PluginChoice(Strict):
    """A plugin by name with its options; YAML may write just the name, or a mapping
    ``{name: ..., option: value}``."""

    name: str
    options: dict[str, Any] = Field(default_factory=dict)
    _resolved: Any = PrivateAttr(default=None)

    @model_validator(mode="before")
    @classmethod
    def _from_yaml(cls, value):
        if isinstance(value, str):
            return {"name": value}
        if isinstance(value, dict) and "options" not in value:
            rest = dict(value)
            return {"name": rest.pop("name", None), "options": rest}
        return value

    @property
    def opts(self):
        """The options validated by the plugin's own model (set by :func:`load_case`)."""
        return self._resolved

    def as_yaml(self):
        return {"name": self.name, **self.options} if self.options else self.name


class Fluid(Strict):
    rho0: Real = Field(1.0, gt=0, description="reference density [kg m-3]")
    nu: Real = Field(ge=0, description="kinematic viscosity [m2 s-1]; 0 for an inviscid run")
    c0: Real = Field(gt=0, description="artificial sound speed [m s-1], about 10 x max speed")


class HScaling(Strict):
    """h growing slower than dx falls, so the neighbour number grows with resolution: at fixed
    h/dx SPH's lattice error is a constant (Zhu, Hernquist & Li, ApJ 800, 6, 2015)."""

    exponent: Real = Field(gt=0, le=1, description="h proportional to dx^exponent (1: a fixed h/dx; 0.5: the "
                                                   "neighbour number grows as 1/dx in 2D)")
    reference_resolution: Count = Field(ge=1, description="the resolution at which h/dx = discretization.h_over_dx")


class Discretization(Strict):
    resolution: Count = Field(ge=1, description="particles per reference length (scene-defined, e.g. L/dx); enough "
                                                "that a particle can half-fill its kernel support (checked by compose)")
    kernel: PluginChoice = Field(default_factory=lambda: PluginChoice(name="gaussian"))
    h_over_dx: Real | None = Field(None, gt=0, description="smoothing length over spacing; kernel default if unset")
    h_scaling: HScaling | None = Field(None, description="h/dx = h_over_dx (dx_ref / dx)^(1 - exponent), dx_ref the "
                                                         "spacing at reference_resolution; null keeps h/dx fixed")


def _density_diffusion(value):
    """The delta-SPH term by plugin name; ``{kind: NAME, delta: ...}`` (the first case files'
    form) is read as ``{name: NAME, delta: ...}`` and ``kind: none`` as no term."""
    if isinstance(value, dict) and "kind" in value and "name" not in value:
        rest = dict(value)
        kind = rest.pop("kind")
        return None if kind in (None, "none") else {"name": kind, **rest}
    return None if value == "none" else value


def _none_is_off(value):
    return None if value == "none" else value


class Physics(Strict):
    viscous: PluginChoice | None = Field(description="viscous operator; null for an inviscid run")
    equation_of_state: PluginChoice = Field(default_factory=lambda: PluginChoice(name="linear"),
                                            description="p(rho); 'linear' is p = c0^2 (rho - rho0)")
    pressure_gradient: PluginChoice | None = Field(
        None, description="pressure term of the momentum equation (e.g. sum, monaghan); null for 'sum', the paper's")
    continuity: PluginChoice | None = Field(
        None, description="velocity-divergence term of the continuity equation (e.g. volume, mass); null for the "
                          "pressure gradient's energy partner (volume for sum, mass for monaghan)")
    density_diffusion: Annotated[PluginChoice | None, BeforeValidator(_density_diffusion)] = Field(
        None, description="delta-SPH term in the continuity equation (e.g. molteni_colagrossi, antuono); null for none")
    shifting: Annotated[PluginChoice | None, BeforeValidator(_none_is_off)] = Field(
        None, description="particle shifting after every step (e.g. fickian); null for none")
    forces: list[PluginChoice] = Field(default_factory=list)
    boundaries: list[PluginChoice] = Field(default_factory=list,
                                           description="boundary handlers (e.g. dummy_wall, periodic); a free "
                                                       "surface needs none")

    @model_validator(mode="before")
    @classmethod
    def _none_is_inviscid(cls, value):
        if isinstance(value, dict) and value.get("viscous") in ("none", "inviscid"):
            return {**value, "viscous": None}
        return value


class Time(Strict):
    t_end: Real = Field(gt=0, description="final time [s]")
    integrator: PluginChoice = Field(default_factory=lambda: PluginChoice(name="rk4"))
    cfl: Real = Field(0.5, gt=0, le=4, description="acoustic Courant number: dt <= cfl h / (c0 + max|u|)")
    viscous_number: Real | None = Field(None, gt=0, le=1, description="dt <= viscous_number h^2 / nu (default: the "
                                                                     "integrator's own, 0.125 for rk4)")
    force_number: Real = Field(0.25, gt=0, le=1, description="dt <= force_number sqrt(h / max|g|)")


class Output(Strict):
    every: Real = Field(gt=0, description="interval between recorded frames [s]; larger than time.t_end "
                                          "records t = 0 and t_end only")
    diagnostics: list[PluginChoice] = Field(
        default_factory=lambda: [PluginChoice(name=n) for n in ("energy", "dissipation", "momentum")]
    )
    snapshots: bool = Field(False, description="also record particle positions, velocities, density, pressure")
    snapshot_every: Real | None = Field(None, gt=0, description="interval between snapshots [s], a whole multiple "
                                                                "of output.every (default: every frame); frames "
                                                                "between them hold no particle data (NaN)")
    checkpoint_every: Real | None = Field(None, gt=0, description="interval between checkpoints [s], a whole "
                                                                  "multiple of output.every (default: every frame); "
                                                                  "--resume goes back to the last one")


class Health(Strict):
    """Run-time checks; a run that fails one stops as diverged."""

    max_density_deviation: Real = Field(0.5, gt=0, description="largest |rho/rho0 - 1| tolerated")
    max_extent_growth: Real = Field(20.0, gt=1, description="largest growth of the particle cloud's extent")


class Case(Strict):
    # the name becomes the file name <out>/<name>.nc: no path separator, no leading dot (so no
    # '..'), at most 120 characters, so the output stays inside the folder the user chose
    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$", max_length=120)
    scene: PluginChoice
    fluid: Fluid
    discretization: Discretization
    physics: Physics
    time: Time
    output: Output
    health: Health = Field(default_factory=Health)
    _origin: Any = PrivateAttr(default=None)  # (file, YAML node) when read by load_case

    def where(self, key: str) -> str:
        """'file:line: ' of a dotted key for messages about this case ('' when not read from a file)."""
        if self._origin is None:
            return ""
        source, node = self._origin
        return f"{source}{_locate(node, tuple(int(p) if p.isdigit() else p for p in key.split('.')))}: "

    def plugin_choices(self):
        """(dotted key, kind, choice) of every plugin the case names, in the order of the case model."""
        for term in _CHOICES:
            value = self._at(term.key)
            if value is None:
                continue
            if term.many:
                yield from ((f"{term.key}.{i}", term.kind, choice) for i, choice in enumerate(value))
            else:
                yield term.key, term.kind, value

    def _at(self, key: str):
        node = self
        for part in key.split("."):
            node = getattr(node, part)
        return node

    def to_dict(self) -> dict:
        """Plain data with plugin choices written as in YAML (round-trips through load)."""
        data = self.model_dump(mode="json")
        for section, key in _RECORDED_WHEN_NAMED:  # a case without them reads and records as before they existed
            if data[section][key] is None:
                del data[section][key]
        for key, _, choice in self.plugin_choices():
            set_path(data, key.split("."), choice.as_yaml())
        return data

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.to_dict(), sort_keys=False)


# (section, key) of options added after case files were recorded: left out of the record while
# null, so older checkpoints resume and a sweep's run ids (a hash of the record) stay the same
_RECORDED_WHEN_NAMED = (("physics", "pressure_gradient"), ("physics", "continuity"), ("physics", "shifting"),
                        ("discretization", "h_scaling"))


# ---------------------------------------------------------------------------------------------
# loading


def set_path(data: dict, path: list[str], value) -> None:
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


def _locate(node: yaml.Node | None, loc: tuple) -> str:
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


def _fields_at(loc: tuple) -> list[str]:
    """Field names of the model that holds the last element of ``loc``."""
    model: Any = Case
    for part in loc[:-1]:
        field = getattr(model, "model_fields", {}).get(part)
        if field is None:
            return []
        ann = field.annotation
        for candidate in getattr(ann, "__args__", ()) or (ann,):
            if isinstance(candidate, type) and issubclass(candidate, BaseModel):
                model = candidate
                break
        else:
            return []
    return list(getattr(model, "model_fields", {}))


def _short(text: str, limit: int = 60) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _describe(err: dict, loc: tuple, allowed: list[str]) -> str:
    key = _short(".".join(str(p) for p in loc), 100)
    if not loc:
        return err["msg"]
    if err["type"] == "extra_forbidden":
        close = difflib.get_close_matches(str(loc[-1]), allowed, n=1)
        hint = f"did you mean '{close[0]}'? " if close else ""
        return f"unknown key '{key}': {hint}allowed here: {', '.join(allowed)}"
    if err["type"] == "missing":
        return f"missing key '{key}'"
    value = err.get("input")
    if err["type"] == "model_type":  # a scalar or a list where a section or a plugin belongs
        got = {list: "a list", tuple: "a list", type(None): "null", bool: "a boolean",
               str: f"'{_short(str(value), 30)}'"}
        got = got.get(type(value), "a number" if isinstance(value, (int, float)) else type(value).__name__)
        if (err.get("ctx") or {}).get("class_name") == "PluginChoice":
            return f"key '{key}': expected a plugin name, or a mapping with its name and options (got {got})"
        return f"key '{key}': expected a mapping with keys {', '.join(_fields_at(loc + ('',)))} (got {got})"
    shown = f" (got {_short(repr(value))})" if not isinstance(value, (dict, list, tuple)) else ""
    return f"key '{key}': {err['msg']}{shown}"


def _joined(lines: list[str]) -> CaseError:
    """One message: the first MAX_MESSAGE_LINES problems, then how many more there are."""
    shown = lines[:MAX_MESSAGE_LINES]
    if len(lines) > MAX_MESSAGE_LINES:
        shown.append(f"... and {len(lines) - MAX_MESSAGE_LINES} more problems")
    return CaseError("\n".join(shown))


def _model_in(annotation) -> Any:
    """The pydantic model an annotation holds (through Optional and list), or None."""
    for candidate in getattr(annotation, "__args__", ()) or (annotation,):
        if isinstance(candidate, type) and issubclass(candidate, BaseModel):
            return candidate
        inner = _model_in(candidate) if getattr(candidate, "__args__", None) else None
        if inner is not None:
            return inner
    return None


def _user_loc(loc: tuple) -> tuple:
    """The error location as the user wrote it: a PluginChoice keeps its inline YAML options
    under "options", which is dropped from the key (a user's own key 'options' elsewhere stays)."""
    out, model = [], Case
    for part in loc:
        if model is PluginChoice and part == "options":
            model = None
            continue
        out.append(part)
        if isinstance(part, int) or model is None:
            continue
        field = model.model_fields.get(part)
        model = _model_in(field.annotation) if field is not None else None
    return tuple(out)


def _errors(exc: ValidationError, source: str, node) -> CaseError:
    lines = []
    for err in exc.errors():
        loc = _user_loc(tuple(err["loc"]))
        lines.append(f"{source}{_locate(node, loc)}: {_describe(err, loc, _fields_at(loc))}")
    return _joined(lines)


def _number_fields(model: type[BaseModel]) -> set[str]:
    """Fields of a plugin's options model that hold numbers (int or float, bool excluded)."""
    out = set()
    for name, field in model.model_fields.items():
        ann = field.annotation
        for candidate in getattr(ann, "__args__", ()) or (ann,):
            if candidate in (int, float):
                out.add(name)
    return out


def _option_problems(options_model, raw: dict, resolved) -> list[tuple[tuple, str]]:
    """(sub-key, problem) for plugin options pydantic accepts but a case must not: booleans
    for numbers, and floats that are not finite or outside the representable range."""
    problems = []
    for name in _number_fields(options_model):
        if isinstance(raw.get(name), bool):
            problems.append(((name,), "Input should be a number, not a boolean"))
    for name in type(resolved).model_fields:
        value = getattr(resolved, name)
        values = value if isinstance(value, (tuple, list)) else (value,)
        for v in values:
            if isinstance(v, float) and not math.isfinite(v):
                problems.append(((name,), f"Input should be a finite number (got {v!r})"))
                break
            if isinstance(v, float) and v != 0 and not SMALLEST <= abs(v) <= LARGEST:
                problems.append(((name,), f"Input should be 0 or of magnitude between {SMALLEST:g} and "
                                          f"{LARGEST:g} (got {v!r})"))
                break
    return problems


def _resolve_plugins(case: Case, source: str, node) -> None:
    """Check every named plugin exists and validate its options with its own model."""
    problems = []
    for key, kind, choice in case.plugin_choices():
        loc = tuple(int(p) if p.isdigit() else p for p in key.split("."))
        try:
            plugin = registry.get(kind, choice.name)
        except registry.UnknownPlugin as exc:
            problems.append(f"{source}{_locate(node, loc)}: key '{key}': {exc}")
            continue
        except Exception as exc:  # an installed entry point whose module does not load
            problems.append(f"{source}{_locate(node, loc)}: key '{key}': {kind} '{choice.name}' is installed but "
                            f"does not load ({exc.__class__.__name__}: {exc})")
            continue
        options_model = getattr(plugin, "options", None)
        if options_model is None:
            continue
        allowed = list(options_model.model_fields)
        try:
            choice._resolved = options_model.model_validate(choice.options)
        except ValidationError as exc:
            for err in exc.errors():
                sub = loc + tuple(err["loc"])
                problems.append(f"{source}{_locate(node, sub)}: {_describe(err, sub, allowed)}")
            continue
        except Exception as exc:  # a plugin validator that raises something else
            problems.append(f"{source}{_locate(node, loc)}: key '{key}': options refused "
                            f"({exc.__class__.__name__}: {exc})")
            continue
        for sub, problem in _option_problems(options_model, choice.options, choice._resolved):
            sub = loc + sub
            problems.append(f"{source}{_locate(node, sub)}: key '{'.'.join(map(str, sub))}': {problem}")
    if problems:
        raise _joined(problems)


def load_case(path: str | Path, overrides: dict[str, Any] | None = None) -> Case:
    """Read, override, validate and resolve a case file; raises CaseError on any bad input."""
    path = Path(path)
    data, node = read_yaml(path)
    if not isinstance(data, dict):
        raise CaseError(f"{path}: a case file is a YAML mapping with keys {', '.join(Case.model_fields)}")
    for key, value in (overrides or {}).items():
        set_path(data, key.split("."), value)
    case = case_from_dict(data, str(path), node)
    case._origin = (str(path), node)
    return case


def case_from_dict(data: dict, source: str = "<case>", node=None) -> Case:
    try:
        case = Case.model_validate(data)
    except ValidationError as exc:
        raise _errors(exc, source, node) from None
    _resolve_plugins(case, source, node)
    return case


def _plugin_keys(model: type[BaseModel], prefix: str = ""):
    """The dotted keys of every plugin choice in the case model, in its order."""
    for name, field in model.model_fields.items():
        inner = _model_in(field.annotation)
        if inner is PluginChoice:
            yield prefix + name
        elif inner is not None:
            yield from _plugin_keys(inner, f"{prefix}{name}.")


def _choices_in_model_order() -> list:
    """The term table's rows in the order the case model holds their keys; a plugin field of the
    model without a row, or a row without a field, fails here, when sphflow is imported."""
    by_key = {t.key: t for t in TERMS}
    keys = list(_plugin_keys(Case))
    if set(keys) != set(by_key):
        raise RuntimeError(f"sphflow.terms.TERMS and the case model disagree: fields without a row "
                           f"{sorted(set(keys) - set(by_key))}, rows without a field {sorted(set(by_key) - set(keys))}")
    return [by_key[k] for k in keys]


_CHOICES = _choices_in_model_order()
