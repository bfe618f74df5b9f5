"""`sphflow report` adds each run's energy budget where the run recorded the rates, and a run
without the rates has none.

The numbers of the report's table are checked against an independent computation from the
run's raw variables (written out here, not sphflow.energy.budget's code): the change of each energy
between the first and last frame, each rate's step integral (its ``_integral`` variable's
change), the trapezoid over the frames summed by hand and Richardson's (T_h - T_2h) / 3; and
against the physics of the case: the stretching square has no walls, forces or diffusion, so
every term but the fluid's viscous dissipation is zero and that one closes E_k + E_el to the
integrator's error (the closing itself is tested in test_energy_budget.py).
"""
import re

import numpy as np
import pytest
import xarray as xr

from sphflow.energy.budget import NEEDED
from sphflow.sweep.report import make_report
from support import small_sweep

RATES = ("viscous_power_fluid", "wall_viscous_power", "wall_pressure_power", "wall_elastic_rate",
         "diffusion_elastic_rate", "body_power")
ROW = re.compile(r"^\| (change of E_k|change of E_el|change of E_pot|integral of [^|]+) \| ([^|]+) \|[^|]*\|([^|]*)\|([^|]*)\|$")


def trapezoid_by_hand(t, y):
    return float(sum(0.5 * (y[k] + y[k + 1]) * (t[k + 1] - t[k]) for k in range(len(t) - 1)))


def report_rows(text: str, run_id: str) -> dict[str, list[str]]:
    """The rows of the run's budget table in report.md, by label: [joules, trapezoid, error estimate]."""
    section = text.split(f"(run {run_id})", 1)[1].split("\n### ", 1)[0]
    found = {}
    for line in section.splitlines():
        if match := ROW.match(line.strip()):
            found[match[1]] = [cell.strip() for cell in match.groups()[1:]]
    return found


def test_the_report_has_the_budget_of_each_run_that_recorded_the_rates(tmp_path):
    out, manifest = small_sweep(tmp_path, "cases/stretch.yaml",
                                "set: {discretization.resolution: 8, time.t_end: 0.04, output.every: 0.01}\n"
                                "grid:\n  output.diagnostics: [[energy], [energy, energy_budget, energy_rates]]\n")
    make_report(out)
    text = (out / "report.md").read_text()
    assert "## Energy budget" in text
    recorded = 0
    for record in manifest.runs.values():
        with xr.open_dataset(out / "runs" / f"{record.id}.nc") as ds:
            if not all(name in ds for name in NEEDED):
                assert f"(run {record.id})" not in text
                continue
            recorded += 1
            ds = ds.load()
        rows = report_rows(text, record.id)
        t = ds.time.values
        ek, eel = (float(ds[name][-1] - ds[name][0]) for name in ("kinetic_energy", "elastic_energy"))
        assert float(rows["change of E_k"][0]) == pytest.approx(ek, rel=1e-6)  # printed to 7 digits
        assert float(rows["change of E_el"][0]) == pytest.approx(eel, rel=1e-6)
        assert float(rows["change of E_pot"][0]) == 0.0  # no body force
        viscous = rows["integral of viscous dissipation, fluid pairs"]
        stepped = float(ds.viscous_power_fluid_integral[-1] - ds.viscous_power_fluid_integral[0])
        assert float(viscous[0]) == pytest.approx(stepped, rel=1e-6)
        y = ds.viscous_power_fluid.values
        assert float(viscous[1]) == pytest.approx(trapezoid_by_hand(t, y), rel=1e-6)
        # five frames: T_h over all, T_2h over every other one
        richardson = (trapezoid_by_hand(t, y) - trapezoid_by_hand(t[::2], y[::2])) / 3
        assert float(viscous[2]) == pytest.approx(richardson, rel=0.05)  # printed to 2 digits
        # the physics: no walls, forces or diffusion, and the viscous integral closes E_k + E_el
        for label in [k for k in rows if k.startswith("integral of ") and "viscous dissipation" not in k]:
            assert float(rows[label][0]) == 0.0, label
        assert stepped < 0.0
        assert abs(ek + eel - stepped) < 1e-6 * abs(stepped)
    assert recorded == 1
