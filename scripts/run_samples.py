"""The samples of one protocol stage in a dem run file (for the scripts beside this one)."""
import numpy as np


def stage_names(f):
    """The protocol's stage names, in order (pour, settle, motion, relax)."""
    return [n.decode() if isinstance(n, bytes) else str(n)
            for n in f["parameters/protocol"].attrs["stage_names"]]


def stage_samples(f, stage, path):
    """Indices of the observables' samples taken during `stage` of the open run file f."""
    names = stage_names(f)
    if stage not in names:
        raise SystemExit("%s: no %s stage" % (path, stage))
    idx = np.flatnonzero(f["observables/stage/value"][()].astype(int) == names.index(stage))
    if idx.size == 0:
        raise SystemExit("%s: the %s stage has no sample" % (path, stage))
    return idx
