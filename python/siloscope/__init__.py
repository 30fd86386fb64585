"""Siloscope from Python: read dem's run files, evaluate the continuum column models.

    import siloscope
    run = siloscope.read_run("run.h5")
    sigma = run.observable("sigma_zz")[run.last_sample_of("settle")]   # m g/d^2 per slab
    z = run.slab_centres                                                # d above the floor
    model = siloscope.janssen([0.5, 1.5, 2.5], radius=3, rho=1.15, l=4.0)  # at depths h, d
    row = siloscope.fit({"h": h, "sigma_zz": s1}, {"h": h, "sigma_zz": s2}, radius=3, rho=1.15,
                        mu_w=0.5)                  # compare's table row: fits, verdict, reason
    one = siloscope.fit_model(h, s1, model="janssen", radius=3, rho=1.15, l=4.0)  # one model

Units are dem's: lengths in bead diameters d, masses in bead masses m, time in tau = sqrt(d/g),
stress in m g/d^2 (docs/physics.md). Every array comes with its unit: ``run.units[name]``.
"""
from ._core import ParameterError, fit_model, janssen, k_from_friction, parameters, vanel_clement
from .run_file import Run, read_run
from .table_row import fit

__all__ = ["ParameterError", "Run", "fit", "fit_model", "janssen", "k_from_friction", "parameters",
           "read_run", "vanel_clement"]
