"""dem's run file (HDF5 in the H5MD layout) as numpy arrays with their units."""
from dataclasses import dataclass, field

import h5py
import numpy as np


@dataclass
class Run:
    """One run file: observables [samples, ...], the final particles, the protocol's stages."""

    path: str
    scenario_toml: str
    silo_radius: float                      # d
    slab_edges: np.ndarray                  # d, [S + 1], floor at 0
    time: np.ndarray                        # tau, [T]
    stage_of_sample: np.ndarray             # index into stages, [T]
    stages: list                            # (name, end_step, ended_by)
    observables: dict = field(default_factory=dict)   # name -> array [T] or [T, S]
    particles: dict = field(default_factory=dict)     # name -> array [N] or [N, 3], final state
    units: dict = field(default_factory=dict)         # name -> unit text ("d", "m g/d^2", ...)

    def observable(self, name):
        """An observable by name (``run.units[name]`` is its unit)."""
        try:
            return self.observables[name]
        except KeyError:
            raise KeyError(f"{self.path}: no observable '{name}'; it has: "
                           + ", ".join(sorted(self.observables))) from None

    def last_sample_of(self, stage):
        """Index of the last sample taken in the named stage."""
        names = [s[0] for s in self.stages]
        if stage not in names:
            raise KeyError(f"{self.path}: no stage '{stage}'; it has: {', '.join(names)}")
        samples = np.flatnonzero(self.stage_of_sample == names.index(stage))
        if samples.size == 0:
            raise KeyError(f"{self.path}: stage '{stage}' has no sample")
        return int(samples[-1])

    @property
    def slab_centres(self):
        """Heights z of the slab centres above the floor, d."""
        return 0.5 * (self.slab_edges[1:] + self.slab_edges[:-1])


def _unit(obj):
    value = obj.attrs.get("unit", "")
    return value.decode() if isinstance(value, bytes) else str(value)


def read_run(path):
    """Reads a finished run file written by ``dem run``; errors name the file."""
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise OSError(f"{path}: not a readable HDF5 run file ({e})") from None
    with f:
        if "observables" not in f or "parameters" not in f:
            raise ValueError(f"{path}: no /observables or /parameters (not a dem run file)")
        params = f["parameters"]
        protocol = params["protocol"].attrs
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in protocol["stage_names"]]
        ended_by = [n.decode() if isinstance(n, bytes) else str(n) for n in protocol["stage_ended_by"]]
        stages = list(zip(names, [int(s) for s in protocol["stage_end_steps"]], ended_by))
        scenario = params["scenario_toml"][()]
        run = Run(path=str(path),
                  scenario_toml=scenario.decode() if isinstance(scenario, bytes) else str(scenario),
                  silo_radius=float(params.attrs["silo.radius"]) if "silo.radius" in params.attrs
                  else float(str(params.attrs.get("silo_radius", "nan"))),
                  slab_edges=np.asarray(f["observables/slab_edges"][()], dtype=float),
                  time=np.empty(0), stage_of_sample=np.empty(0, dtype=int), stages=stages)
        run.units["slab_edges"] = "d"
        run.units["time"] = "tau"
        obs = f["observables"]
        for name, group in obs.items():
            if not isinstance(group, h5py.Group) or "value" not in group:
                continue
            run.observables[name] = np.asarray(group["value"][()])
            run.units[name] = _unit(group["value"])
            if run.time.size == 0 and "time" in group:
                run.time = np.asarray(group["time"][()], dtype=float)
        if "stage" in run.observables:
            run.stage_of_sample = run.observables["stage"].astype(int)
        grains = f["particles/grains"]
        for name in ("position", "velocity", "angular_velocity"):
            if name in grains:
                run.particles[name] = np.asarray(grains[name]["value"][-1])
                run.units[name] = _unit(grains[name]["value"]) or {
                    "position": "d", "velocity": "sqrt(g d)", "angular_velocity": "1/tau"}[name]
        for name, unit in (("radius", "d"), ("mass", "m"), ("id", "")):
            if name in grains:
                item = grains[name]
                # A time-dependent id (H5MD's varying particle number): its last frame.
                item = item["value"] if isinstance(item, h5py.Group) else item
                run.particles[name] = np.asarray(item[-1] if item.ndim == 2 else item[()])
                run.units[name] = _unit(item) or unit
        # The final frame has every bead (earlier ones mark beads not yet poured by id = -1).
        return run
