"""Writing results as JSON: JSON has no NaN or infinity and does not know numpy's types."""
from __future__ import annotations

import numpy as np


def finite_or_null(o):
    """A copy of `o` with every number that could not be computed (NaN, inf) as None,
    numpy arrays and scalars as Python lists and numbers, and keys as strings."""
    if isinstance(o, dict):
        return {str(k): finite_or_null(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [finite_or_null(v) for v in o]
    if isinstance(o, np.ndarray):
        return finite_or_null(o.tolist())
    if isinstance(o, (float, np.floating)):
        return float(o) if np.isfinite(o) else None
    if isinstance(o, np.integer):
        return int(o)
    if isinstance(o, np.bool_):
        return bool(o)
    return o


def json_default(o):
    """json.dump's `default`: numpy scalars and arrays that finite_or_null did not reach."""
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(type(o))
