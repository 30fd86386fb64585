"""The table row of `compare` for profiles given from Python: fits, deviation, verdict, reason.

The row is made by the `compare` executable itself (`compare --profile ... --format json`), so
its numbers and its verdict are exactly the ones the command line prints: nothing of the
verdict rule is written again in Python.
"""
import json
import os
import shutil
import subprocess
import tempfile
from collections.abc import Mapping

import numpy as np

from ._paths import COMPARE_EXECUTABLE


def _compare_executable(given):
    for candidate in (given, os.environ.get("SILOSCOPE_COMPARE"), COMPARE_EXECUTABLE):
        if candidate and os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return candidate
    found = shutil.which("compare")
    if found:
        return found
    raise FileNotFoundError("the compare executable was not found: build Siloscope "
                            "(bash scripts/setup.sh run) or pass compare=PATH")


def _write_csv(profile, path, index):
    """One seed's arrays as the CSV that `compare --profile` reads."""
    names = [n for n in ("h", "z") if n in profile]
    if len(names) != 1:
        raise ValueError(f"profile {index}: give exactly one of 'h' (depth below the free "
                         f"surface, d) or 'z' (height above the floor, d)")
    if "sigma_zz" not in profile:
        raise ValueError(f"profile {index}: no 'sigma_zz' (m g/d^2)")
    columns = [names[0], "sigma_zz"] + [n for n in ("sigma_zz_se", "phi") if n in profile]
    unknown = sorted(set(profile) - set(columns) - {"h", "z"})
    if unknown:
        raise ValueError(f"profile {index}: unknown key(s) {', '.join(unknown)}; use h or z, "
                         f"sigma_zz, sigma_zz_se, phi")
    data = [np.asarray(profile[c], dtype=float).ravel() for c in columns]
    if any(d.size != data[0].size for d in data):
        raise ValueError(f"profile {index}: the arrays {', '.join(columns)} differ in length")
    with open(path, "w") as f:
        f.write(",".join(columns) + "\n")
        for row in zip(*data):
            f.write(",".join(repr(float(v)) for v in row) + "\n")


def fit(*profiles, radius=None, rho=None, mu_w=None, mu=None, stress_column=None,
        chunk_value=None, window_top=None, window_bottom=None, density=None, tolerance=None,
        resamples=None, bootstrap_seed=None, compare=None):
    """Fits and judges one point from its seeds' profiles, as `compare --profile` does.

    Each profile is one seed: a file `compare --profile` reads (CSV, LAMMPS fix ave/chunk), or a
    mapping of arrays: ``h`` (depth below the free surface, d) or ``z`` (height above the floor,
    d), ``sigma_zz`` (m g/d^2), optionally ``sigma_zz_se`` and ``phi``. ``radius`` (d), ``rho``
    (m/d^3), ``mu_w`` and ``mu`` are needed unless the files' headers give them; the other
    keywords are compare's options of the same name (None: compare's default).

    Returns the row of compare's JSON table as a dict: the fits (``l_over_R``, ``k``, ``a``,
    ``chi2dof_janssen``, ``chi2dof_vc``, ``aic_janssen``, ...), the deviation with its interval
    (``deviation_rms``, ``deviation_rms_low``, ``deviation_rms_high``), ``verdict``, ``leaning``,
    ``reason`` and ``verdict_confidence``; NaN where compare has no number. ``row["context"]``
    holds the lines saying how the numbers were made (the verdict rule among them).
    """
    if not profiles:
        raise ValueError("fit() needs at least one profile (one per seed)")
    executable = _compare_executable(compare)
    with tempfile.TemporaryDirectory(prefix="siloscope-fit-") as scratch:
        files = []
        for i, p in enumerate(profiles):
            if isinstance(p, (str, os.PathLike)):
                files.append(os.fspath(p))
            elif isinstance(p, Mapping):
                files.append(os.path.join(scratch, f"seed{i + 1}.csv"))
                _write_csv(p, files[-1], i + 1)
            else:
                raise TypeError(f"profile {i + 1}: a file name or a mapping of arrays, not "
                                f"{type(p).__name__}")
        options = {"--radius": radius, "--profile-rho": rho, "--profile-mu-w": mu_w,
                   "--profile-mu": mu, "--stress-column": stress_column,
                   "--chunk-value": chunk_value, "--window-top": window_top,
                   "--window-bottom": window_bottom, "--density": density,
                   "--tolerance": tolerance, "--resamples": resamples,
                   "--bootstrap-seed": bootstrap_seed}
        command = [executable, "--profile", *files, "--results", os.path.join(scratch, "results"),
                   "--no-plots", "--format", "json"]
        for name, value in options.items():
            if value is not None:
                command += [name, str(value)]
        run = subprocess.run(command, capture_output=True, text=True)
        if run.returncode != 0:
            message = run.stderr.strip().splitlines()[-1] if run.stderr.strip() else ""
            raise ValueError(message.removeprefix("compare: error: ") or
                             f"compare exited with {run.returncode}")
    table = json.loads(run.stdout)
    row = {k: float("nan") if v is None else v for k, v in table["rows"][0].items()}
    row["context"] = table["context"]
    return row
