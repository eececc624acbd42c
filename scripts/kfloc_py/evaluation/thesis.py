"""The thesis' published results (SEED_NOTES.md), to print beside ours."""

# Table 3.11: EKF vs UKF on the simulated underwater data, position error (m).
TABLE_3_11 = {
    "ekf": {"mean": 0.1629, "std": 0.0909, "max": 0.5435, "rmse": 0.1866},
    "ukf": {"mean": 0.2382, "std": 0.1288, "max": 1.0181, "rmse": 0.2708},
}


def reference_for(model: str, algorithm: str):
    """The thesis' column for an estimator of this model and algorithm, if any."""
    if (model or "").lower() == "underwater":
        return TABLE_3_11.get((algorithm or "").lower())
    return None
