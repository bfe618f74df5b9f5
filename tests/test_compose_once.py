"""`sphflow run` composes its case once (issue 19, "work done twice": the command composed it to
refuse bad input, then ``run_case`` composed it again, so a sweep's child did the work twice)."""
from pathlib import Path

from typer.testing import CliRunner

from sphflow.cli.app import app
from sphflow.model import compose as compose_module

STRETCH = Path(__file__).resolve().parents[1] / "cases" / "stretch.yaml"


def test_a_run_composes_its_case_once(tmp_path, monkeypatch):
    """Every compose ends with the refusals (``check``); counting them counts the compositions."""
    composed = []
    check = compose_module.check

    def counted(model):
        composed.append(model)
        check(model)

    monkeypatch.setattr(compose_module, "check", counted)
    done = CliRunner().invoke(app, ["run", str(STRETCH), "--out", str(tmp_path), "--set", "discretization.resolution=8",
                                    "--set", "time.t_end=0.01", "--set", "output.every=0.01"])
    assert done.exit_code == 0, done.output
    assert len(composed) == 1
