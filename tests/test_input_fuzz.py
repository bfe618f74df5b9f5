"""Property-based: mutants of the valid case files never crash sphflow.

Each mutant of cases/stretch.yaml or cases/rotating_patch.yaml (keys deleted or renamed with a
typo, values replaced by wrong types, negative, zero, huge, tiny, NaN or infinite numbers,
strings, lists or mappings, new keys, path-like names, YAML syntax broken in the text) goes
through `sphflow validate`: the exit code is 0 or 2, never a traceback, and a refusal is one
message that names the file. A smaller property runs mutants with `sphflow run --out DIR`
(tiny resolution and t_end forced): exit 0, 2 or 3, and an invalid file writes nothing.

The counts of inputs tried are printed at the end of the module and written to
<pytest basetemp>/input_fuzz_counts.json. Derandomized, so CI tries the same inputs every time.
"""
import json
import math
import subprocess
from collections import Counter
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from sphflow.cli.app import app
from support import SPHFLOW

ROOT = Path(__file__).resolve().parents[1]
BASES = {name: yaml.safe_load((ROOT / "cases" / f"{name}.yaml").read_text()) for name in ("stretch", "rotating_patch")}
for data in BASES.values():  # validating builds the particles: keep the valid base cheap
    data["discretization"]["resolution"] = 12

COUNTS: Counter = Counter()
SETTINGS = dict(deadline=None, derandomize=True, database=None, print_blob=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                       HealthCheck.function_scoped_fixture])


@pytest.fixture(scope="module", autouse=True)
def report_counts(request, tmp_path_factory):
    yield
    record = tmp_path_factory.getbasetemp() / "input_fuzz_counts.json"
    record.write_text(json.dumps(dict(sorted(COUNTS.items())), indent=1))
    line = "input fuzz: " + ", ".join(f"{k} {v}" for k, v in sorted(COUNTS.items())) + f" (recorded in {record})"
    capture = request.config.pluginmanager.getplugin("capturemanager")
    if capture is not None:
        with capture.global_and_fixture_disabled():
            print("\n" + line)
    else:
        print(line)


# ---------------------------------------------------------------------------------------------
# mutations


def paths(node, prefix=()):
    """Every path to a value of the parsed case (mapping keys and list indices)."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield prefix + (k,)
            yield from paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield prefix + (i,)
            yield from paths(v, prefix + (i,))


def parent(data, path):
    node = data
    for p in path[:-1]:
        node = node[p]
    return node


SPECIAL_NUMBERS = [0, -0.0, -1, -1e-3, 1, 2, 3, 6, 1e-300, 1e-31, 1e300, -1e300, 1e31, 10**30, 2**63, 10**100,
                   math.nan, math.inf, -math.inf, 0.5, 4.0000001, 1e9, 46341, 1e5]
PATH_NAMES = ["../escape", "..", "a/../../b", "/etc/passwd", "a\\b", ".hidden", "x" * 300, "sub/dir", "ok.name",
              "C:evil", "name\x00", "\u00e9t\u00e9"]
PLUGIN_NAMES = ["gaussian", "morris", "monaghan_gingold", "rk4", "none", "inviscid", "radial", "energy",
                "square_patch", "circular_patch", "cube_patch", "wendland_c2", "reference", "axis_profile"]

values = st.one_of(
    st.none(),
    st.booleans(),
    st.sampled_from(SPECIAL_NUMBERS),
    st.integers(-5, 40),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.sampled_from(PATH_NAMES + PLUGIN_NAMES + ["1e-3", "nan", ".inf", "yes", "", " "]),
    st.lists(st.one_of(st.integers(-3, 3), st.text(max_size=3)), max_size=3),
    st.dictionaries(st.text(max_size=6), st.one_of(st.integers(-3, 3), st.none()), max_size=2),
    st.fixed_dictionaries({"name": st.sampled_from(PLUGIN_NAMES + ["nope"])},
                          optional={"eps": st.sampled_from(SPECIAL_NUMBERS), "beta": st.floats()}),
)

JUNK = [":", ": :", "[", "]", "{", "}", "\t", "&a ", "*undefined ", "- ", "'", '"', "? ", "!!python/object:os.system ",
        "%YAML 1.1\n", "---\n", "\x00", "\n  bad: [1,\n", "\nname: again\n", "<<: *x\n", "@", "`", "\n\t- x\n",
        "\ufeff", "\xff", "!!float ", "!!binary ", "|\n", "> ", "#", "=", "\r", "\n" + " " * 7 + "deep: 1\n"]
WHOLE_FILES = ["", "\n", "[]", "42", "null", "- a\n- b\n", "just text", "[" * 3000, "{a: " * 3000,
               "a: &a [*a]\n", "a: &a [1,1,1,1,1,1,1,1,1,1]\nb: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a]\n"
               "c: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b]\nd: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c]\n"
               "e: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d]\nf: [*e,*e,*e,*e,*e,*e,*e,*e,*e,*e]\n",
               "name: x\nname: y\n", "? [a, b]\n: 1\n", "\x00\x01\x02"]


def typo(draw, key) -> str:
    key = str(key)
    i = draw(st.integers(0, max(len(key) - 1, 0)))
    how = draw(st.sampled_from(["drop", "double", "swap", "case", "suffix", "replace"]))
    if how == "drop" and len(key) > 1:
        return key[:i] + key[i + 1:]
    if how == "double":
        return key[:i] + key[i:i + 1] * 2 + key[i + 1:]
    if how == "swap" and len(key) > 1:
        i = min(i, len(key) - 2)
        return key[:i] + key[i + 1] + key[i] + key[i + 2:]
    if how == "case":
        return key.upper() if key != key.upper() else key.lower() + "_"
    if how == "replace":
        return key[:i] + "x" + key[i + 1:]
    return key + "s"


@st.composite
def mutants(draw, run_tiny=False):
    """(YAML text, what was done) of a mutated base case."""
    base = draw(st.sampled_from(sorted(BASES)))
    if not run_tiny and draw(st.integers(0, 19)) == 19:  # (runs explore values; validate covers files)
        return draw(st.sampled_from(WHOLE_FILES)), ["whole file"]
    data = json.loads(json.dumps(BASES[base]))
    done = []
    for _ in range(draw(st.integers(0 if run_tiny else 1, 2 if run_tiny else 3))):
        options = list(paths(data))
        kinds = ["delete", "rename", "replace", "replace", "replace", "insert", "scale", "scale"]
        kind = draw(st.sampled_from(kinds + ["scale"] * 8 if run_tiny else kinds))
        if not options:
            break
        path = draw(st.sampled_from(options))
        node = parent(data, path)
        key = path[-1]
        if kind == "delete":
            del node[key]
        elif kind == "rename" and isinstance(node, dict):
            new = typo(draw, key)
            node[new] = node.pop(key)
            kind = f"rename to {new!r}"
        elif kind == "scale" and isinstance(node[key], (int, float)) and not isinstance(node[key], bool):
            # a plausible edit: many stay valid, some make the run unstable
            factor = draw(st.sampled_from([0.1, 0.5, 2, 4, 10, 0, -1]))
            node[key] = type(node[key])(node[key] * factor)
            kind = f"scale by {factor}"
        elif kind == "insert" and isinstance(node, dict):
            new_key = draw(st.sampled_from(["extra", "nu", "kernel", "L", "name", "options", "dt", "1", "every"]))
            node[new_key] = draw(values)
        else:
            node[key] = draw(values)
            kind = f"replace with {node[key]!r:.40}"
        done.append(f"{kind} at {'.'.join(map(str, path))}")
    if run_tiny:  # runs stay tiny whatever the mutation did, so only validity is explored
        tiny = (("discretization", "resolution", 6), ("time", "t_end", 0.01), ("output", "every", 0.005))
        for section, key, value in tiny:
            if isinstance(data.get(section), dict):
                data[section][key] = value
    text = yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
    if not run_tiny and draw(st.integers(0, 4)) == 4:
        at = draw(st.integers(0, len(text)))
        junk = draw(st.sampled_from(JUNK))
        text = text[:at] + junk + text[at:]
        done.append(f"inject {junk!r} at offset {at}")
    return text, done


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "mutant.yaml"
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    return path


def check_refusal(message: str, path: Path, done) -> None:
    """One message, naming the file (and, counted, a key)."""
    flat = " ".join(message.split())
    assert "Traceback" not in message, (done, message)
    assert flat.count("error:") == 1, (done, message)
    assert str(path) in flat, (done, message)
    COUNTS["refusals naming a key"] += "key '" in flat


# ---------------------------------------------------------------------------------------------
# properties

runner = CliRunner()


@settings(max_examples=1000, **SETTINGS)
@given(mutant=mutants())
@example(mutant=("name: ../escape\n", ["path name"]))
@example(mutant=(yaml.safe_dump({**BASES["stretch"], "name": "a/../../b"}), ["path name"]))
@example(mutant=(yaml.safe_dump({**BASES["stretch"], "name": ".."}), ["path name"]))
@example(mutant=(yaml.safe_dump({**BASES["stretch"], "fluid": {**BASES["stretch"]["fluid"], "nu": math.nan}}),
                 [".nan"]))
@example(mutant=(yaml.safe_dump({**BASES["stretch"], "fluid": {**BASES["stretch"]["fluid"], "c0": math.inf}}),
                 [".inf"]))
def test_validate_never_crashes(tmp_path, mutant):
    text, done = mutant
    path = write(tmp_path, text)
    res = runner.invoke(app, ["validate", str(path)])
    COUNTS["validate (in process)"] += 1
    COUNTS[f"validate exit {res.exit_code}"] += 1
    assert res.exception is None or isinstance(res.exception, SystemExit), (done, repr(res.exception))
    assert res.exit_code in (0, 2), (done, res.output)
    if res.exit_code == 2:
        check_refusal(res.output, path, done)


@settings(max_examples=6, **SETTINGS)
@given(mutant=mutants())
def test_validate_never_crashes_in_a_real_process(tmp_path, mutant):
    text, done = mutant
    path = write(tmp_path, text)
    res = subprocess.run([str(SPHFLOW), "validate", str(path)], capture_output=True, text=True, timeout=120)
    COUNTS["validate (subprocess)"] += 1
    assert "Traceback" not in res.stderr + res.stdout, (done, res.stderr)
    assert res.returncode in (0, 2), (done, res.stderr)
    if res.returncode == 2:
        check_refusal(res.stderr, path, done)


@settings(max_examples=10, **SETTINGS)
@given(mutant=mutants(run_tiny=True))
@example(mutant=(yaml.safe_dump({**BASES["stretch"], "name": "../escape"}), ["path name"]))
@example(mutant=(yaml.safe_dump({**BASES["stretch"], "fluid": {**BASES["stretch"]["fluid"], "c0": 0.5},
                                 "time": {**BASES["stretch"]["time"], "t_end": 0.05, "cfl": 4.0}}), ["unstable"]))
def test_run_never_crashes_and_writes_nothing_for_bad_input(tmp_path, mutant):
    text, done = mutant
    folder = tmp_path / "work"
    out = folder / "out"
    out.mkdir(parents=True, exist_ok=True)
    for stale in out.iterdir():
        stale.unlink()
    path = write(folder, text)
    res = subprocess.run([str(SPHFLOW), "run", str(path), "--out", str(out)], capture_output=True, text=True,
                         timeout=300)
    COUNTS["run (subprocess)"] += 1
    COUNTS[f"run exit {res.returncode}"] += 1
    assert "Traceback" not in res.stderr + res.stdout, (done, res.stderr)
    assert res.returncode in (0, 2, 3), (done, res.stderr)
    assert sorted(p.name for p in folder.iterdir()) == ["mutant.yaml", "out"], (done, "wrote outside --out")
    if res.returncode == 2:
        check_refusal(res.stderr, path, done)
        assert not list(out.iterdir()), (done, "output written for an invalid file")
