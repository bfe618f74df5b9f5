"""Case files: pydantic models, safe YAML loading, ``--set`` overrides and located errors.

Everything a user can get wrong in a case is caught here, before anything runs, and reported
as one :class:`CaseError` naming the file, the line, the dotted key and what is allowed.
Plugin names are checked against the installed entry points and plugin options against the
plugin's own options model, so a case can only name plugins that exist.
"""
from __future__ import annotations

import difflib
import re
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError, model_validator

from . import registry


class CaseError(ValueError):
    """Bad input: the CLI prints the message and exits with status 2."""


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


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
    rho0: float = Field(1.0, gt=0, description="reference density [kg m-3]")
    nu: float = Field(ge=0, description="kinematic viscosity [m2 s-1]; 0 for an inviscid run")
    c0: float = Field(gt=0, description="artificial sound speed [m s-1], about 10 x max speed")


class Discretization(Strict):
    resolution: int = Field(ge=1, description="particles per reference length (scene-defined, e.g. L/dx)")
    kernel: PluginChoice = Field(default_factory=lambda: PluginChoice(name="gaussian"))
    h_over_dx: float | None = Field(None, gt=0, description="smoothing length over spacing; kernel default if unset")


class DensityDiffusion(Strict):
    kind: Literal["none", "molteni_colagrossi"] = "none"
    delta: float = Field(0.1, ge=0, le=1, description="delta of the delta-SPH term D = delta h c0 lap(rho)")


class Physics(Strict):
    viscous: PluginChoice | None = Field(description="viscous operator; null for an inviscid run")
    density_diffusion: DensityDiffusion = Field(default_factory=DensityDiffusion)
    forces: list[PluginChoice] = Field(default_factory=list)

    @model_validator(mode="before")
    @classmethod
    def _none_is_inviscid(cls, value):
        if isinstance(value, dict) and value.get("viscous") in ("none", "inviscid"):
            return {**value, "viscous": None}
        return value


class Time(Strict):
    t_end: float = Field(gt=0, description="final time [s]")
    integrator: PluginChoice = Field(default_factory=lambda: PluginChoice(name="rk4"))
    cfl: float = Field(0.5, gt=0, le=4, description="acoustic Courant number: dt <= cfl h / (c0 + max|u|)")
    viscous_number: float = Field(0.125, gt=0, le=1, description="dt <= viscous_number h^2 / nu")
    force_number: float = Field(0.25, gt=0, le=1, description="dt <= force_number sqrt(h / max|g|)")


class Output(Strict):
    every: float = Field(gt=0, description="interval between recorded frames [s]")
    diagnostics: list[PluginChoice] = Field(
        default_factory=lambda: [PluginChoice(name=n) for n in ("energy", "dissipation", "momentum")]
    )
    snapshots: bool = Field(False, description="also record particle positions, velocities, density, pressure")


class Health(Strict):
    """Run-time checks; a run that fails one stops as diverged."""

    max_density_deviation: float = Field(0.5, gt=0, description="largest |rho/rho0 - 1| tolerated")
    max_extent_growth: float = Field(20.0, gt=1, description="largest growth of the particle cloud's extent")


class Case(Strict):
    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$", max_length=120)
    scene: PluginChoice
    fluid: Fluid
    discretization: Discretization
    physics: Physics
    time: Time
    output: Output
    health: Health = Field(default_factory=Health)

    def plugin_choices(self):
        """(dotted key, kind, choice) of every plugin the case names."""
        yield "scene", "scene", self.scene
        yield "discretization.kernel", "kernel", self.discretization.kernel
        if self.physics.viscous is not None:
            yield "physics.viscous", "viscous", self.physics.viscous
        for i, f in enumerate(self.physics.forces):
            yield f"physics.forces.{i}", "force", f
        yield "time.integrator", "integrator", self.time.integrator
        for i, d in enumerate(self.output.diagnostics):
            yield f"output.diagnostics.{i}", "diagnostic", d

    def to_dict(self) -> dict:
        """Plain data with plugin choices written as in YAML (round-trips through load)."""
        data = self.model_dump(mode="json")
        for key, _, choice in self.plugin_choices():
            _set_path(data, key.split("."), choice.as_yaml())
        return data

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.to_dict(), sort_keys=False)


# ---------------------------------------------------------------------------------------------
# loading


def _set_path(data: dict, path: list[str], value) -> None:
    node = data
    for part in path[:-1]:
        if isinstance(node, list):
            if not (part.isdigit() and int(part) < len(node)):
                raise CaseError(f"--set {'.'.join(path)}: '{part}' is not an index of that list (0..{len(node) - 1})")
            node = node[int(part)]
            continue
        child = node.get(part)
        if isinstance(child, str):  # "morris" -> {"name": "morris"} to set one of its options
            child = node[part] = {"name": child}
        elif not isinstance(child, (dict, list)):
            child = node[part] = {}
        node = child
    if isinstance(node, list):
        if not (path[-1].isdigit() and int(path[-1]) < len(node)):
            raise CaseError(f"--set {'.'.join(path)}: '{path[-1]}' is not an index of that list (0..{len(node) - 1})")
        node[int(path[-1])] = value
    else:
        node[path[-1]] = value


def parse_overrides(items: list[str]) -> dict[str, Any]:
    """``KEY=VALUE`` strings to a mapping; VALUE is read as a YAML scalar (1e-3, true, morris)."""
    out = {}
    for item in items:
        key, sep, raw = item.partition("=")
        if not sep or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z0-9_]+)*", key.strip()):
            raise CaseError(f"--set {item!r}: expected KEY=VALUE with KEY a dotted path such as fluid.nu=0.01")
        try:
            out[key.strip()] = yaml.safe_load(raw) if raw.strip() else None
        except yaml.YAMLError as exc:
            raise CaseError(f"--set {item!r}: the value is not valid YAML ({exc})") from None
    return out


def _read_yaml(path: Path) -> tuple[Any, yaml.Node | None]:
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise CaseError(f"{path}: no such file") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as exc:
        raise CaseError(f"{path}: cannot be read ({exc.__class__.__name__})") from None
    try:
        return yaml.safe_load(text), yaml.compose(text)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f":{mark.line + 1}:{mark.column + 1}" if mark else ""
        raise CaseError(f"{path}{where}: malformed YAML: {exc.problem}") from None
    except yaml.YAMLError as exc:
        raise CaseError(f"{path}: malformed YAML: {exc}") from None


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


def _describe(err: dict, loc: tuple, allowed: list[str]) -> str:
    key = ".".join(str(p) for p in loc)
    if err["type"] == "extra_forbidden":
        close = difflib.get_close_matches(str(loc[-1]), allowed, n=1)
        hint = f"did you mean '{close[0]}'? " if close else ""
        return f"unknown key '{key}': {hint}allowed here: {', '.join(allowed)}"
    if err["type"] == "missing":
        return f"missing key '{key}'"
    value = err.get("input")
    shown = f" (got {value!r})" if not isinstance(value, (dict, list)) else ""
    return f"key '{key}': {err['msg']}{shown}"


def _errors(exc: ValidationError, source: str, node) -> CaseError:
    lines = []
    for err in exc.errors():
        # a PluginChoice keeps its inline YAML options under "options": drop it from the key
        loc = tuple(p for p in err["loc"] if p != "options")
        lines.append(f"{source}{_locate(node, loc)}: {_describe(err, loc, _fields_at(loc))}")
    return CaseError("\n".join(lines))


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
        options_model = getattr(plugin, "options", None)
        if options_model is None:
            continue
        try:
            choice._resolved = options_model(**choice.options)
        except ValidationError as exc:
            for err in exc.errors():
                sub = loc + tuple(err["loc"])
                allowed = list(options_model.model_fields)
                problems.append(f"{source}{_locate(node, sub)}: {_describe(err, sub, allowed)}")
    if problems:
        raise CaseError("\n".join(problems))


def load_case(path: str | Path, overrides: dict[str, Any] | None = None) -> Case:
    """Read, override, validate and resolve a case file; raises CaseError on any bad input."""
    path = Path(path)
    data, node = _read_yaml(path)
    if not isinstance(data, dict):
        raise CaseError(f"{path}: a case file is a YAML mapping with keys {', '.join(Case.model_fields)}")
    for key, value in (overrides or {}).items():
        _set_path(data, key.split("."), value)
    return case_from_dict(data, str(path), node)


def case_from_dict(data: dict, source: str = "<case>", node=None) -> Case:
    try:
        case = Case.model_validate(data)
    except ValidationError as exc:
        raise _errors(exc, source, node) from None
    _resolve_plugins(case, source, node)
    return case
