"""The siloscope Python package: the models against their closed forms, a run file read back."""
import os
import subprocess
import sys

import numpy as np
import pytest

import siloscope


def test_janssen_is_the_closed_form():
    # sigma_zz = rho g l (1 - exp(-h/l)) (paper eq. 1)
    h = np.linspace(0.0, 40.0, 81)
    rho, l = 1.15, 6.0
    sigma = siloscope.janssen(h, radius=10, rho=rho, l=l)
    assert sigma.shape == h.shape
    np.testing.assert_allclose(sigma, rho * l * (1 - np.exp(-h / l)), rtol=1e-7, atol=1e-10)


def test_janssen_from_friction_gives_l_from_r_mu_w_k():
    h = np.array([1.0, 5.0, 20.0])
    by_friction = siloscope.janssen(h, radius=10, rho=1.0, mu_w=0.5, k=0.8)
    by_l = siloscope.janssen(h, radius=10, rho=1.0, l=10 / (2 * 0.5 * 0.8))
    np.testing.assert_allclose(by_friction, by_l, rtol=1e-9)


def test_vanel_clement_is_hydrostatic_above_a_and_screened_below():
    # paper eq. 2: rho g h above a; rho g (a + l (1 - exp(-(h - a)/l))) below
    rho, a, l = 1.1, 8.0, 5.0
    h = np.linspace(0.0, 40.0, 161)
    sigma = siloscope.vanel_clement(h, radius=10, rho=rho, a=a, l=l)
    expected = np.where(h < a, rho * h, rho * (a + l * (1 - np.exp(-(h - a) / l))))
    np.testing.assert_allclose(sigma, expected, rtol=1e-7, atol=1e-10)


def test_jaky_k_is_one_minus_sin_phi():
    mu = 0.5
    assert siloscope.k_from_friction("jaky", mu, 0.3) == pytest.approx(1 - np.sin(np.arctan(mu)), rel=1e-14)


def test_bad_parameters_name_themselves():
    with pytest.raises(ValueError, match="radius"):
        siloscope.janssen([1.0], radius=-1, rho=1.0, l=2.0)
    with pytest.raises(ValueError, match="raduis"):
        siloscope.janssen([1.0], raduis=3, rho=1.0, l=2.0)
    names = [p["name"] for p in siloscope.parameters("vanel-clement", screening_length=True)]
    assert "a" in names and "l" in names


def test_read_run_gives_observables_and_particles_with_units(tmp_path):
    dem = os.environ.get("SILOSCOPE_DEM")
    if not dem:
        pytest.skip("SILOSCOPE_DEM (the dem executable) not set; ctest sets it")
    out = tmp_path / "run.h5"
    subprocess.run([dem, "run", "--out", str(out), "--set", "particles.count=120",
                    "--set", "silo.radius=2.5", "--set", "settle.max_time=3",
                    "--set", "output.interval=0.5"],
                   check=True, stdout=subprocess.DEVNULL, env={**os.environ, "OMP_NUM_THREADS": "1"})
    run = siloscope.read_run(str(out))
    assert run.silo_radius == 2.5
    assert [s[0] for s in run.stages][:2] == ["pour", "settle"]
    sigma = run.observable("sigma_zz")
    assert sigma.ndim == 2 and sigma.shape == (run.time.size, run.slab_edges.size - 1)
    assert run.units["sigma_zz"] == "m g/d^2"
    assert run.units["apparent_mass"] == "m"
    last = run.last_sample_of("settle")
    n = run.particles["position"].shape[0]
    assert n == 120 and np.isfinite(run.particles["position"]).all()
    # The filling mass is the beads' mass, and the floor carries at most the column's weight.
    assert run.observable("filling_mass")[last] == pytest.approx(run.particles["mass"].sum(), rel=1e-12)
    assert 0 < run.observable("apparent_mass")[last] <= 1.05 * run.observable("filling_mass")[last]
    # The bottom slab's stress times the floor area is about the floor load (both measure it).
    floor = run.observable("floor_stress_force")[last] * np.pi * run.silo_radius ** 2
    assert floor == pytest.approx(run.observable("apparent_mass")[last], rel=1e-9)
    with pytest.raises(KeyError, match="no observable 'sigma_xx'"):
        run.observable("sigma_xx")


def test_read_run_refuses_a_file_that_is_not_a_run(tmp_path):
    bad = tmp_path / "bad.h5"
    bad.write_text("not hdf5")
    with pytest.raises(OSError, match="bad.h5"):
        siloscope.read_run(str(bad))


def test_example_fits_a_profile(tmp_path):
    root = os.environ.get("SILOSCOPE_ROOT")
    if not root:
        pytest.skip("SILOSCOPE_ROOT not set; ctest sets it")
    pytest.importorskip("matplotlib")
    figure = tmp_path / "fit.png"
    result = subprocess.run([sys.executable, os.path.join(root, "examples", "fit_a_profile.py"),
                             os.path.join(root, "examples", "janssen_profile.csv"), "--png", str(figure)],
                            check=True, capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"})
    assert figure.stat().st_size > 10000
    # The example's profile was made with l = 6 d: the fit finds it.
    l_fit = float(result.stdout.split("l =")[1].split()[0])
    assert l_fit == pytest.approx(6.0, rel=0.05)


# ---- fit(): compare's table row for profiles given from Python --------------------------------

R, MU_W, K, PHI = 3.0, 0.5, 0.8, 0.6
RHO = PHI * 6 / np.pi
L = R / (2 * MU_W * K)  # 3.75 d


def seeds_of(model, rng_seed, count=4, **shape):
    """`count` seeds of a column model on 26 slabs of 1 d (the deepest on the floor): each seed
    with its own whole-profile factor (2 %) and an independent scatter per slab (1 %)."""
    rng = np.random.default_rng(rng_seed)
    h = np.arange(26) + 0.5
    exact = model(h, radius=R, rho=RHO, l=L, **shape)
    return [{"h": h, "sigma_zz": exact * (1 + 0.02 * rng.standard_normal())
             * (1 + 0.01 * rng.standard_normal(h.size))} for _ in range(count)]


@pytest.mark.parametrize("rng_seed", [1, 2, 3])
def test_fit_gives_the_table_row_and_janssen_holds_on_a_janssen_column(rng_seed):
    row = siloscope.fit(*seeds_of(siloscope.janssen, rng_seed), radius=R, rho=RHO, mu_w=MU_W,
                        resamples=200)
    assert row["verdict"] == "Janssen holds", row["reason"]
    assert row["seeds"] == 4 and row["mu_w"] == MU_W and row["R_over_d"] == R
    # The deviation and its interval: bounded by the tolerance (5 %), the value inside.
    assert row["deviation_rms_low"] <= row["deviation_rms"] <= row["deviation_rms_high"] <= 0.05
    assert 0.5 <= row["verdict_confidence"] <= 1.0
    # The fit finds the screening length the profile was made with: l/R = 1.25.
    assert row["l_over_R"] == pytest.approx(L / R, rel=0.1)
    assert row["l_over_R_err"] > 0
    assert row["chi2dof_janssen"] > 0 and np.isfinite(row["aic_janssen"])
    assert row["weights"] == "stderr" and isinstance(row["reason"], str)
    assert any("verdict" in line for line in row["context"])


def test_fit_sees_a_hydrostatic_zone_in_a_vanel_clement_column():
    row = siloscope.fit(*seeds_of(siloscope.vanel_clement, 7, a=8.0), radius=R, rho=RHO,
                        mu_w=MU_W, resamples=200)
    assert row["verdict"] == "hydrostatic zone", row["reason"]
    # The zone's depth, to within a slab (1 d); in the fixed length unit, here d.
    assert row["a"] == pytest.approx(8.0, abs=1.0)
    assert row["zone_a_low"] < row["zone_a_high"]


def test_fit_reads_profile_files_and_names_bad_input(tmp_path):
    root = os.environ.get("SILOSCOPE_ROOT")
    if not root:
        pytest.skip("SILOSCOPE_ROOT not set; ctest sets it")
    lammps = os.path.join(root, "tests", "data", "lammps")
    row = siloscope.fit(os.path.join(lammps, "silo_seed1.profile"),
                        os.path.join(lammps, "silo_seed2.profile"), radius=10, mu_w=0.5,
                        stress_column="v_szz", resamples=200)
    assert row["seeds"] == 2 and row["verdict"] in ("Janssen holds", "hydrostatic zone",
                                                    "breaks down", "undecided")
    with pytest.raises(ValueError, match="sigma_zz"):
        siloscope.fit({"h": [0.5, 1.5]}, radius=R)
    with pytest.raises(ValueError, match="differ in length"):
        siloscope.fit({"h": [0.5, 1.5], "sigma_zz": [1.0]}, radius=R)
    with pytest.raises(ValueError, match="--tolerance"):
        siloscope.fit(*seeds_of(siloscope.janssen, 1), radius=R, rho=RHO, mu_w=MU_W, tolerance=-1)
