"""`sphflow report` adds each run's energy budget where the run recorded the rates: the table the
report shows is the one sphflow.budget computes from the run's own dataset (the closing itself is
tested in test_energy_budget.py), and a run without the rates has none."""
import xarray as xr

from sphflow.budget import NEEDED, budget, markdown
from sphflow.report import make_report
from support import small_sweep


def test_the_report_has_the_budget_of_each_run_that_recorded_the_rates(tmp_path):
    out, manifest = small_sweep(tmp_path, "cases/stretch.yaml",
                                "set: {discretization.resolution: 8, time.t_end: 0.04, output.every: 0.02}\n"
                                "grid:\n  output.diagnostics: [[energy], [energy, energy_budget, energy_rates]]\n")
    make_report(out)
    text = (out / "report.md").read_text()
    assert "## Energy budget" in text
    recorded = 0
    for record in manifest.runs.values():
        with xr.open_dataset(out / "runs" / f"{record.id}.nc") as ds:
            if all(name in ds for name in NEEDED):
                recorded += 1
                assert markdown(budget(ds.load()), "").split("\n", 1)[1] in text  # its own table, line for line
            else:
                assert f"(run {record.id})" not in text
    assert recorded == 1
