"""The standing wave's energy history: the exact mode's own power balance, and the wave_energy
diagnostic on a synthetic frame whose energies are known in closed form."""
import numpy as np
import pytest

from sphflow.plugin import Frame
from sphflow_std.diagnostics.wave_energy import DIAGNOSTIC
from sphflow_std.scenes.standing_wave import SCENE
from sphflow_std.scenes.standing_wave_reference import StandingWave

NU = {50: 3.96994e-3, 500: 3.96994e-4, 5000: 3.96994e-5}  # wave Reynolds numbers at kh = pi


@pytest.mark.parametrize("bottom", ["free_slip", "no_slip"])
@pytest.mark.parametrize("depth", [0.08, 0.5])
@pytest.mark.parametrize("re", list(NU))
def test_the_mode_loses_its_energy_to_its_own_dissipation(re, depth, bottom):
    """dE/dt = -2 mu int D:D of the mode's own fields, for the steady and the 2-omega part of
    the energy apart: it holds only if the null vector meets the stress-free surface and the
    bottom conditions, and the quadrature resolves the vortical layers (1e-11 measured)."""
    wave = StandingWave(1.0, depth, 9.81, NU[re], bottom)
    (e0, d0), (e2, d2) = wave._quadratic(True), wave._quadratic(False)
    s = wave.mode
    assert abs(2 * s.real * e0 + d0) < 1e-9 * d0
    assert abs(2 * s * e2 + d2) < 1e-9 * abs(d2)


def test_the_energy_oscillates_by_rate_over_two_omega():
    """Over a free-slip bottom the dissipation of the irrotational mode goes as cos^2(omega t), so
    E(t)/envelope oscillates by rate / (2 omega) to leading order: the miss falls with nu."""
    misses = []
    for nu in NU.values():
        wave = StandingWave(1.0, 0.5, 9.81, nu, "free_slip")
        t = np.linspace(0.0, 2 * np.pi / wave.frequency, 801)
        wiggle = wave.energy_ratio(t) / np.exp(-wave.energy_decay_rate * t)
        misses.append(abs(0.5 * np.ptp(wiggle) / (wave.energy_decay_rate / (2 * wave.frequency)) - 1))
    assert misses[0] < 0.1 and misses[1] < misses[0] / 2.5 and misses[2] < misses[1] / 2.5, misses


def synthetic_frame(b, db, t, elastic_gain, potential_gain):
    """The wave's start (20 particles per wavelength) with velocity b s and acceleration db s."""
    opts = SCENE.options()
    ctx = type("Ctx", (), {"resolution": 20, "rho0": 1000.0, "nu": NU[50], "c0": 22.15, "wall_layers": 4})()
    init = SCENE.build(opts, ctx)
    s = SCENE.mode_shape(opts, ctx, init.x, 0.0)
    reference = SCENE.reference(opts, ctx)
    start = {"kinetic": 0.5 * float(np.sum(init.m[:, None] * init.v**2)), "elastic": 3.0, "potential": -7.0}
    frame = Frame(t=t, dim=2, h=0.0667, mu=1.0 * NU[50], rho0=1000.0, c0=22.15, x=init.x, v=b * s, rho=init.rho,
                  m=init.m, p=0 * init.rho, acc=db * s, acc_viscous=0 * s, drho=0 * init.rho,
                  elastic_energy=3.0 + elastic_gain, potential_energy=-7.0 + potential_gain, start_energy=start,
                  reference=reference, reference_at=lambda tt: SCENE.reference_at(opts, ctx, tt),
                  scene_field=lambda name, x, tt: getattr(SCENE, name)(opts, ctx, x, tt))
    return frame, init, s, reference, SCENE.reference_at(opts, ctx, t)


def test_wave_energy_on_a_synthetic_frame():
    """A frame whose velocity and acceleration are multiples of the mode shape: the mode energy is
    M (B^2 + dB^2 / omega^2) / 2 and its error the prescribed 10% above the exact mode's; the
    mechanical energy relative to the start adds the elastic and potential gains to E_k."""
    t = 0.7
    _, init, s, reference, exact = synthetic_frame(1.0, 0.0, t, 0.0, 0.0)
    b0, omega = reference["mode_amplitude_0"], reference["frequency"]
    # choose B, dB/dt on the exact mode's phase with 1.1 times its oscillator energy
    b, db = np.sqrt(1.1 * exact["mode_energy_ratio"]) * b0 * np.array([0.6, 0.8 * omega])
    frame, init, s, _, _ = synthetic_frame(b, db, t, 0.02, -0.005)
    out = DIAGNOSTIC.compute(frame, None)
    mass = float(np.sum(init.m[:, None] * s * s))
    assert out["mode_energy"] == pytest.approx(0.5 * mass * (b * b + (db / omega) ** 2), rel=1e-12)
    assert out["mode_energy_error"] == pytest.approx(0.1, rel=1e-9)
    ek = 0.5 * float(np.sum(init.m[:, None] * (b * s) ** 2))
    expected = (ek + 0.015) / (frame.start_energy["kinetic"] * exact["mechanical_energy_ratio"]) - 1
    assert out["wave_energy"] == pytest.approx(ek + 0.015, rel=1e-12)
    assert out["wave_energy_error"] == pytest.approx(expected, rel=1e-12)
    assert DIAGNOSTIC.variables(2, None)["mode_energy_error"].error_of


def test_a_resumed_wave_measures_from_the_same_start(tmp_path, monkeypatch):
    """The start energies come from the built state, not from the first frame of this process:
    a run stopped by SIGTERM and resumed from its checkpoint records the same wave_energy and
    mode_energy, to the last bit, as a run never stopped."""
    import signal
    import subprocess
    import time

    import xarray as xr
    from support import SPHFLOW

    monkeypatch.setenv("HDF5_USE_FILE_LOCKING", "FALSE")

    def args(out, *extra):
        return [str(SPHFLOW), "run", "cases/standing_wave.yaml", "--out", str(out), "--set", "discretization.resolution=20",
                "--set", "time.t_end=0.2", "--set", "output.every=0.02", "--set", "output.checkpoint_every=0.04", *extra]

    assert subprocess.run(args(tmp_path / "full"), capture_output=True, text=True, timeout=300).returncode == 0
    proc = subprocess.Popen(args(tmp_path / "cut"), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    checkpoint, deadline = tmp_path / "cut" / "standing_wave.ckpt.npz", time.time() + 300
    while not checkpoint.exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    assert proc.communicate(timeout=120) and proc.returncode == 130
    resumed = subprocess.run(args(tmp_path / "cut", "--resume"), capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    with xr.open_dataset(tmp_path / "full" / "standing_wave.nc") as a, xr.open_dataset(tmp_path / "cut" / "standing_wave.nc") as b:
        for name in ("wave_energy", "wave_energy_error", "mode_energy", "mode_energy_error"):
            np.testing.assert_array_equal(a[name].values, b[name].values)
