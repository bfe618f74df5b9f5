"""How a run ends: interrupted by a signal or diverged, it keeps every frame it wrote."""
import signal
import subprocess
import time

import numpy as np
import pytest
import xarray as xr

from support import SPHFLOW, frames_written, run_progress, signal_after_frames

CASE = "cases/stretch.yaml"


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
    assert "Traceback" not in err and "interrupted" in err and "E_k/E_k0" not in err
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
    assert "E_k/E_k0" not in res.stderr  # no gap to the reference of a run that did not finish
    with xr.open_dataset(tmp_path / "stretch.nc") as ds:
        assert ds.attrs["status"] == "diverged" and "step" in ds.attrs["message"]
        assert ds.sizes["time"] >= 1
        for name in ds.data_vars:
            assert np.isfinite(ds[name]).all(), name


def test_a_completed_run_ends_with_its_gap_to_the_reference(tmp_path):
    """The last line on stderr is E_k/E_k0 at the last frame beside the reference's and the gap,
    the dataset's own kinetic_energy_error; stdout holds only the dataset's path, for scripts. A
    run that does not record the reference diagnostic has no such line."""
    res = subprocess.run(_run_args(tmp_path / "with"), capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    (path,) = res.stdout.splitlines()
    last = res.stderr.strip().splitlines()[-1]
    with xr.open_dataset(path) as ds:
        ek, exact = (float(ds[name][-1] / ds[name][0]) for name in ("kinetic_energy", "kinetic_energy_exact"))
        gap = float(ds.kinetic_energy_error[-1])
    assert last == f"E_k/E_k0 at t = 0.3: {ek:.4f} (reference {exact:.4f}, gap {100 * gap:+.1f}%)"
    assert abs(gap) > 1e-3  # a gap that shows in the printed digits
    res = subprocess.run(_run_args(tmp_path / "without", "--set", "output.diagnostics=[energy]"),
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0 and "E_k/E_k0" not in res.stderr, res.stderr
    res = subprocess.run(_run_args(tmp_path / "alone", "--set", "output.diagnostics=[reference]"),
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0 and res.stderr.strip().splitlines()[-1] == last, res.stderr  # no kinetic_energy recorded


def _run_args(out, *extra):
    return [str(SPHFLOW), "run", CASE, "--out", str(out), "--set", "discretization.resolution=20",
            "--set", "time.t_end=0.3", "--set", "output.every=0.01", *extra]


def _stop_after_frames(out, sig, frames=5):
    return signal_after_frames(_run_args(out), out / "stretch.nc.part", frames, sig)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_resume_gives_the_uninterrupted_result_bit_for_bit(tmp_path, monkeypatch, sig):
    """A run stopped by SIGTERM (finished as interrupted) or killed outright (-9: the .part file
    and the checkpoint stay) resumes from its last checkpoint and ends with exactly the same
    dataset as a run never stopped (same frames, same values to the last bit). A temporary file
    of a checkpoint write cut short by the kill is removed by the resumed run."""
    monkeypatch.setenv("HDF5_USE_FILE_LOCKING", "FALSE")
    full = subprocess.run(_run_args(tmp_path / "full"), capture_output=True, text=True, timeout=300)
    assert full.returncode == 0, full.stderr
    code = _stop_after_frames(tmp_path / "cut", sig)
    assert code == (130 if sig == signal.SIGTERM else -signal.SIGKILL)
    cut_short = tmp_path / "cut" / "stretch.ckpt.npz8hq2tx1c.tmp"  # as Checkpoint.save names them
    cut_short.write_bytes(b"PK\x03\x04 half a zip")
    resumed = subprocess.run(_run_args(tmp_path / "cut", "--resume"), capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    with xr.open_dataset(tmp_path / "full" / "stretch.nc") as a, xr.open_dataset(tmp_path / "cut" / "stretch.nc") as b:
        assert b.attrs["status"] == "completed" and a.sizes["time"] == b.sizes["time"] == 31
        xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
        assert a.attrs["rhs_evaluations"] == b.attrs["rhs_evaluations"]
    assert not (tmp_path / "cut" / "stretch.ckpt.npz").exists() and not cut_short.exists()


def test_resume_refuses_another_case(tmp_path, monkeypatch):
    monkeypatch.setenv("HDF5_USE_FILE_LOCKING", "FALSE")
    assert _stop_after_frames(tmp_path, signal.SIGTERM) == 130
    res = subprocess.run(_run_args(tmp_path, "--resume", "--set", "fluid.nu=0.04"), capture_output=True, text=True)
    assert res.returncode == 2 and "another case" in res.stderr and "Traceback" not in res.stderr


@pytest.mark.parametrize("integrator", ["kick_drift_kick", "kdk_rkl2"])
def test_a_stateful_integrator_resumes_bit_for_bit_from_a_sparser_checkpoint(tmp_path, monkeypatch, integrator):
    """kick_drift_kick carries its last slopes from step to step (kdk_rkl2 those and its balance
    force): they travel in the checkpoint, so a run killed mid-way and resumed from a checkpoint
    taken every third frame ends with the uninterrupted dataset to the last bit (frames after the
    checkpoint are written again)."""
    monkeypatch.setenv("HDF5_USE_FILE_LOCKING", "FALSE")
    full, cut = killed_and_resumed(tmp_path, "--set", f"time.integrator={integrator}",
                                   "--set", "output.checkpoint_every=0.03")
    with xr.open_dataset(full) as a, xr.open_dataset(cut) as b:
        assert b.attrs["status"] == "completed" and a.sizes["time"] == b.sizes["time"] == 31
        xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
        assert a.attrs["rhs_evaluations"] == b.attrs["rhs_evaluations"]


def test_snapshots_off_the_frames_resume_bit_for_bit(tmp_path, monkeypatch):
    """Snapshots every 0.025 s, frames every 0.01 s, checkpoints every third frame: the
    checkpoint records how many snapshots were written, so the run killed after 8 frames resumes
    from t = 0.06 (3 snapshots kept), lands on the snapshot times again and ends with the
    uninterrupted dataset to the last bit, snapshots included."""
    monkeypatch.setenv("HDF5_USE_FILE_LOCKING", "FALSE")
    full, cut = killed_and_resumed(tmp_path, "--set", "output.snapshots=true", "--set", "output.snapshot_every=0.025",
                                   "--set", "output.checkpoint_every=0.03")
    with xr.open_dataset(full) as a, xr.open_dataset(cut) as b:
        assert b.attrs["status"] == "completed" and a.sizes["time"] == b.sizes["time"] == 31
        assert b.snapshot_time.values == pytest.approx([0.025 * k for k in range(13)])
        xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
        assert a.attrs["rhs_evaluations"] == b.attrs["rhs_evaluations"]


def killed_and_resumed(tmp_path, *extra):
    """(dataset of the run never stopped, dataset of the same run killed after 8 frames and resumed)."""
    full = subprocess.run(_run_args(tmp_path / "full", *extra), capture_output=True, text=True, timeout=300)
    assert full.returncode == 0, full.stderr
    signal_after_frames(_run_args(tmp_path / "cut", *extra), tmp_path / "cut" / "stretch.nc.part", 8, signal.SIGKILL)
    resumed = subprocess.run(_run_args(tmp_path / "cut", *extra, "--resume"), capture_output=True, text=True,
                             timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    return tmp_path / "full" / "stretch.nc", tmp_path / "cut" / "stretch.nc"


def test_t_end_a_rounding_past_the_last_frame_ends_there_without_a_sliver_step(tmp_path):
    """t_end = 10 output intervals plus a few ulps: the last frame is t_end, not a 1.7e-18 s step
    after it that the health check calls a collapsed time step (it did: exit 3)."""
    every = 0.0013294338476668587
    res = subprocess.run([str(SPHFLOW), "run", CASE, "--out", str(tmp_path), "--set", "discretization.resolution=10",
                          "--set", f"time.t_end={10 * every + 1.7e-18!r}", "--set", f"output.every={every!r}"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(tmp_path / "stretch.nc") as ds:
        assert ds.attrs["status"] == "completed" and ds.sizes["time"] == 11


def test_sighup_ends_a_run_as_interrupted_and_releases_its_lock(tmp_path, monkeypatch):
    """SIGHUP (a closed terminal) killed the run with exit 129, its dataset left 'running' as .part
    with a stale lock; it now ends like SIGINT and SIGTERM: exit 130, the dataset finished as
    interrupted with its frames, no lock, and the progress file says interrupted."""
    monkeypatch.setenv("HDF5_USE_FILE_LOCKING", "FALSE")
    assert _stop_after_frames(tmp_path, signal.SIGHUP, frames=3) == 130
    with xr.open_dataset(tmp_path / "stretch.nc") as ds:
        assert ds.attrs["status"] == "interrupted" and ds.sizes["time"] >= 3
    assert not (tmp_path / "stretch.nc.part").exists() and not (tmp_path / "stretch.nc.lock").exists()
    record = run_progress(tmp_path / "stretch.nc")
    assert record["status"] == "interrupted" and record["frames"] >= 3
