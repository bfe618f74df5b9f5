"""How a run ends: interrupted by a signal or diverged, it keeps every frame it wrote."""
import signal
import subprocess
import time

import numpy as np
import xarray as xr

from support import SPHFLOW

CASE = "cases/stretch.yaml"


def frames_written(part):
    if not part.exists():
        return 0
    try:
        with xr.open_dataset(part, lock=False) as ds:
            return ds.sizes["time"]
    except OSError:  # caught mid-write: try again
        return 0


def test_sigint_finishes_the_dataset_as_interrupted(tmp_path, monkeypatch):
    monkeypatch.setenv("HDF5_USE_FILE_LOCKING", "FALSE")
    proc = subprocess.Popen([str(SPHFLOW), "run", CASE, "--out", str(tmp_path), "--set", "discretization.resolution=20",
                             "--set", "time.t_end=100", "--set", "output.every=0.02"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    part = tmp_path / "stretch.nc.part"
    deadline = time.time() + 300
    while frames_written(part) < 3 and time.time() < deadline:
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "interrupted" in err
    with xr.open_dataset(tmp_path / "stretch.nc") as ds:
        assert ds.attrs["status"] == "interrupted"
        assert ds.sizes["time"] >= 3 and np.isfinite(ds.kinetic_energy).all()
    assert not part.exists()


def test_unstable_run_stops_as_diverged_and_keeps_its_frames(tmp_path):
    """c0 = 0.5 is below the flow speed (0.7): the density leaves its band and the run says why."""
    res = subprocess.run([str(SPHFLOW), "run", CASE, "--out", str(tmp_path), "--set", "discretization.resolution=20",
                          "--set", "fluid.c0=0.5", "--set", "time.cfl=2.0", "--set", "output.every=0.01"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 3, res.stderr
    assert "Traceback" not in res.stderr and "Likely cause" in res.stderr
    with xr.open_dataset(tmp_path / "stretch.nc") as ds:
        assert ds.attrs["status"] == "diverged" and "step" in ds.attrs["message"]
        assert ds.sizes["time"] >= 1
        for name in ds.data_vars:
            assert np.isfinite(ds[name]).all(), name
