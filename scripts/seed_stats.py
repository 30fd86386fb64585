"""Mean and standard error over seeds (axis 0) for the series scripts: the rule of
dem/column_analysis.hpp (mean_and_standard_error), on numpy arrays."""
import numpy as np


def mean_se(per_seed):
    """Mean over the first axis and its standard error s/sqrt(n); zeros for a single seed."""
    a = np.asarray(per_seed, dtype=float)
    se = a.std(axis=0, ddof=1) / np.sqrt(len(a)) if len(a) > 1 else np.zeros(a.shape[1:])
    return a.mean(axis=0), se
