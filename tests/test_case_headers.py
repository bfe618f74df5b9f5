"""Regression guard on the headers of the shipped case files, pinned from sphflow's own output.

Every case file in cases/ and cases/extremes/ states in its header what it gives as shipped, in
machine-readable lines

    # measured: NAME VALUE at t=T (REFERENCE)
    # command: the shell line that prints it

NAME is a variable of the run's dataset (its value at the frame nearest T) or one of DERIVED
below. The slow tests run each case as shipped and check that every VALUE is what the run records,
to every digit the header prints (half a unit of its last digit): the header's number is the
run's own, not a validation; the comparison against the reference is the diagnostic's (its
``error_of``) or DERIVED's. A run is deterministic on one machine with one numba thread, so the
only slack needed is the rounding of the printed value (another CPU's round-off could move a
chaotic run, the shifted Taylor-Green or the cavity, in its last digit: those are slow tests). The cheap cases (CI_CASES, measured one
core each: see there) run in CI as well. The fast test checks that every case file has both lines.

    python tests/test_case_headers.py cases/X.yaml runs/X.nc   # each header value beside the run's
"""
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
CASES = sorted((ROOT / "cases").glob("*.yaml")) + sorted((ROOT / "cases" / "extremes").glob("*.yaml"))
MEASURED = re.compile(r"^# measured: (\w+) ([-+]?\d+(?:\.(\d+))?(?:e([-+]?\d+))?) at t=([\d.]+) \((.+)\)$")
COMMAND = re.compile(r"^# command: (.+)$")
WAVE_FIT_START = 0.4  # s: the standing wave's fits skip the start-up, as docs/validation_wave.py does

# The cheap cases, in CI: CPU seconds of one run each (one numba thread, 2026-12-20, first run in a
# fresh tree, numba's compilation included; wall times were 6-20 times longer at load average
# 13-25 on 2 cores): poiseuille 18, couette 8, extremes/square 3, extremes/rotating 1.6,
# standing_wave 42; 73 s together. The rest are slow (taylor_green 21 s of CPU but chaotic past
# the shifting's step schedule, cavity 60, stretch 55, tank and rotating patch minutes).
CI_CASES = {"poiseuille.yaml", "couette.yaml", "square.yaml", "rotating.yaml", "standing_wave.yaml"}


def mode_decay_rate_over_exact(case, ds, t):
    """The standing wave's energy decay rate, fitted to the mode amplitude B(t) after 0.4 s (to t),
    over the exact linear rate of the scene's reference (a 5x5 determinant, Lamb art. 349)."""
    from sphflow.analysis.decay import fit_decay

    keep = ds.time.values <= t + 1e-9
    fit = fit_decay(ds.time.values[keep], ds.mode_amplitude.values[keep], float(ds.attrs["reference_frequency"]),
                    start=WAVE_FIT_START)
    return fit.rate / float(ds.attrs["reference_energy_decay_rate"])


def initial_viscous_power_over_exact(case, ds, t):
    """The viscous power P_V at the frame nearest t over the exact initial dE_k/dt of the scene
    (reference_dEk_dt_0: -4 mu A0^2 L^2 for the square, -3 mu A0^2 L^3 for the cube, PHYSICS.md 5.3)."""
    return float(ds.viscous_power.sel(time=t, method="nearest")) / float(ds.attrs["reference_dEk_dt_0"])


def reference_kinetic_energy_error(case, ds, t):
    """(E_k/E_k(0)) at the frame nearest t over the scene's reference (E_k/E_k(0)) there, - 1: what
    the ``reference`` diagnostic records (kinetic_energy_gap), for the cases of the stability
    matrix, which do not record it (their cells leave Re = 20, where the continuum solution of the
    square does not exist)."""
    from sphflow.model.compose import compose
    from sphflow.case.load import load_case
    from sphflow_std.diagnostics.reference import kinetic_energy_gap

    model = compose(load_case(str(case)))
    frame = float(ds.time.sel(time=t, method="nearest"))
    exact = [model.scene.reference_at(model.case.scene.opts, model.scene_context, at)["kinetic_energy"]
             for at in (frame, 0.0)]
    return kinetic_energy_gap(float(ds.kinetic_energy.sel(time=frame)), float(ds.kinetic_energy.sel(time=0.0)), *exact)


DERIVED = {f.__name__: f for f in (mode_decay_rate_over_exact, initial_viscous_power_over_exact,
                                   reference_kinetic_energy_error)}


def header(text: str):
    """([(name, value, half a unit of its last digit, t, reference)], [command]) of a case file's text."""
    measured, commands = [], []
    for line in text.splitlines():
        if m := MEASURED.match(line):
            name, text, decimals, exponent, t, reference = m.groups()
            half_unit = 0.5 * 10.0 ** (-len(decimals or "") + int(exponent or 0))
            measured.append((name, float(text), half_unit, float(t), reference))
        elif m := COMMAND.match(line):
            commands.append(m.group(1))
    return measured, commands


def recorded(case, ds, name, t):
    if name in DERIVED:
        return DERIVED[name](case, ds, t)
    assert name in ds, f"{name} is neither a recorded variable nor one of {sorted(DERIVED)}"
    return float(ds[name].sel(time=t, method="nearest"))


def recordable(case: Path) -> set[str]:
    """The variables the case's diagnostics record, and the DERIVED measures."""
    from sphflow.model.compose import compose
    from sphflow.case.load import load_case

    model = compose(load_case(str(case)))
    return set(DERIVED).union(*(d.plugin.variables(model.dim, d.opts) for d in model.diagnostics))


@pytest.mark.parametrize("case", CASES, ids=lambda c: str(c.relative_to(ROOT / "cases")))
def test_every_case_file_has_a_measured_line_and_a_command(case):
    measured, commands = header(case.read_text())
    assert measured and commands, f"{case.relative_to(ROOT)}: no '# measured:' or '# command:' line"
    unknown = {name for name, *_ in measured} - recordable(case)
    assert not unknown, f"{case.relative_to(ROOT)}: {unknown} is neither recorded nor derived"


def test_every_shipped_case_is_read():
    assert len(CASES) == 16, [c.name for c in CASES]


def test_the_parser_reads_the_printed_precision():
    assert MEASURED.match("# measured: x -0.0230 at t=1 (ref)").group(3) == "0230"
    (line,), commands = header("# measured: velocity_error_l2 +6.54e-02 at t=1.0 (exact series)\n# command: x\n")
    assert line[:2] == ("velocity_error_l2", 0.0654) and line[2] == pytest.approx(5e-5) and commands == ["x"]


def run_as_shipped(case: Path, out: Path) -> Path:
    res = subprocess.run([str(Path(sys.executable).with_name("sphflow")), "run", str(case), "--out", str(out)],
                         capture_output=True, text=True, cwd=ROOT, timeout=4 * 3600)
    assert res.returncode == 0, res.stderr
    return Path(res.stdout.strip().splitlines()[-1])


def case_param(case: Path):
    mark = pytest.mark.validation if case.name in CI_CASES else pytest.mark.slow
    return pytest.param(case, id=str(case.relative_to(ROOT / "cases")), marks=mark)


@pytest.mark.parametrize("case", [case_param(c) for c in CASES])
def test_regression_guard_header_numbers_are_the_shipped_runs(case, tmp_path):
    measured, _ = header(case.read_text())
    with xr.open_dataset(run_as_shipped(case, tmp_path)) as ds:
        assert ds.attrs["status"] == "completed"
        for name, value, half_unit, t, _ in measured:
            got = recorded(case, ds, name, t)
            assert np.isfinite(got) and abs(got - value) <= half_unit * (1 + 1e-9), (name, t, got, value)


def main(case, dataset):
    with xr.open_dataset(dataset) as ds:
        for name, value, _, t, reference in header(Path(case).read_text())[0]:
            print(f"{name} at t={t:g}: header {value:+.6g}, run {recorded(case, ds, name, t):+.6g} ({reference})")


if __name__ == "__main__":
    main(*sys.argv[1:])
