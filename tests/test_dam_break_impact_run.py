"""The dam-break impact against Buchner's (2002) measured wall pressure, at a reduced size:
cases/dam_break_impact.yaml at H/dx = 20 (the case ships 40), to T = t sqrt(g / H) = 8 (about
20 s of CPU on one core).

The sensor on the far wall at 160 mm (Buchner's P1) is reduced to three figures
(``impact_figures``: the impact time where p / (rho g H) first reaches 0.1, the peak within
T = 1 after it, the mean over T = 3.5-5) and compared with the same figures of Buchner's record
(data/dam_break_buchner_p1.csv, TrixiParticles.jl's digitisation: 2.478, 0.687, 0.542; PySPH's
independent one agrees within 0.004, negligible beside the spreads below). The tolerance of a figure is the sum of
two measured spreads of sphflow's own figure (2026-12-20, one numba thread): its change between
H/dx = 20 and 40 (impact time 3.426 -> 3.224, plateau 0.171 -> 0.255, peak 4.50 -> 0.59) and
its change when the step is halved at H/dx 20 (cfl 0.5 -> 0.25: 3.426 -> 3.428, plateau 0.171 ->
0.301: the sloshing after the impact is that sensitive), i.e. the claim is that the error at
H/dx 20 is no larger than what the discretisation moves. Neither holds: the
impact comes 0.95 late (0.75 at H/dx 40) and the plateau is a third of Buchner's (strict xfails
below). The peak is not compared: a sampled acoustic spike at H/dx 20 (4.5), it moves more than
it is off. What holds: the budget closes, and no fluid particle gets among the wall particles.
"""
import pytest

from sphflow.energy.budget import budget
from sphflow_std.diagnostics.dam_break_impact import impact_figures
from sphflow_std.scenes.dam_break import impact_reference
from support import run_dataset

CASE = "cases/dam_break_impact.yaml"
# |figure(H/dx 40) - figure(H/dx 20)| + |figure(cfl 0.25) - figure(cfl 0.5)| at H/dx 20
DISCRETISATION_SPREAD = {"impact_time": 0.202 + 0.002, "plateau": 0.084 + 0.130}
LATE_IMPACT = ("known: the surge reaches the far wall late (impact T = 3.43 at H/dx 20, 3.22 at 40, Buchner "
               "2.48): the no-slip walls under the artificial viscosity take 36-51% of the potential energy "
               "released (wall viscous work), which likely slows the front; free slip reaches the wall on time "
               "(T = 2.54) but drives particles through the walls until the run diverges; the walls' own velocity in "
               "their viscous pairs (slip: wall_velocity) arrives at T = 3.21 at H/dx 20, 3.02 at 40")


@pytest.fixture(scope="module")
def run20(tmp_path_factory):
    return run_dataset(tmp_path_factory.mktemp("impact"), CASE, "discretization.resolution=40", "output.snapshots=false")


def figures(ds):
    return impact_figures(ds.impact_time.values, ds.impact_pressure.values)


@pytest.mark.validation
def test_the_run_reaches_T_8_and_the_energy_budget_closes(run20):
    """Through the impact, the plunging jet and the splash, the joules of E_k + E_el less every
    recorded rate (viscous, walls, diffusion, gravity): 1.4e-4 of the largest flow (gravity's
    1235 J m-1) at H/dx 20, 2.6e-4 at 40; the potential energy's own balance to 6e-5 J m-1. The
    bound is the claim that the budget closes to a tenth of a percent, as dam_break.yaml's
    (kick-drift-kick, 5.8e-2) does not."""
    assert float(run20.impact_time[-1]) == pytest.approx(8.0, abs=1e-6)
    b = budget(run20)
    assert abs(b.residual) < 1e-3 * b.scale
    assert abs(b.potential_residual) < 1e-6 * b.scale


@pytest.mark.validation
def test_no_fluid_particle_gets_among_the_wall_particles(run20):
    """None reaches the first wall layer's centres (0.5 dx past a wall surface): 0.03 dx at H/dx 20."""
    assert float(run20.wall_penetration.max()) < 0.5


@pytest.mark.validation
@pytest.mark.xfail(strict=True, reason="known: 1 particle past a wall surface at H/dx 20, 2 at 40 (0.80 dx deep)")
def test_no_fluid_particle_crosses_a_wall_surface(run20):
    assert int(run20.particles_outside.max()) == 0


@pytest.mark.validation
@pytest.mark.xfail(strict=True, reason=LATE_IMPACT)
def test_the_impact_time_is_buchners_within_the_discretisation_spread(run20):
    got, want = figures(run20)["impact_time"], impact_figures(*impact_reference())["impact_time"]
    assert abs(got - want) <= DISCRETISATION_SPREAD["impact_time"], (got, want)


@pytest.mark.validation
@pytest.mark.xfail(strict=True, reason="known: the plateau after the impact is a third of Buchner's at H/dx 20 "
                                       "(0.17 against 0.54; 0.26 at 40); why was not separated")
def test_the_plateau_is_buchners_within_the_discretisation_spread(run20):
    got, want = figures(run20)["plateau"], impact_figures(*impact_reference())["plateau"]
    assert abs(got - want) <= DISCRETISATION_SPREAD["plateau"], (got, want)


@pytest.fixture(scope="module")
def run20_half_step(tmp_path_factory):
    return run_dataset(tmp_path_factory.mktemp("impact_half_step"), CASE, "discretization.resolution=40",
                       "time.cfl=0.25", "output.snapshots=false", timeout=3600)


@pytest.mark.slow
def test_the_budget_residual_is_the_integrators(run20, run20_half_step):
    """Half the step takes the residual from 1.43e-4 to 1.25e-5 of the largest flow (a factor
    11.4): it is the time integrator's error, which falls at least as its second order (4)."""
    full, half = (budget(ds) for ds in (run20, run20_half_step))
    assert abs(half.residual / half.scale) < abs(full.residual / full.scale) / 4
