"""Python tools of kfloc: launch, log evaluation, sensor verification, Monte Carlo,
mutation check.

One subpackage per concept; each imports only from those listed before it, so the
dependencies run one way (tests/python/test_package_structure.py checks it):

    common/      statistics, table formatting, JSON helpers
    logs/        reading an lcm-log, its ground truth, synthetic logs for tests
    sensors/     sensor kinds, designed parameters, samples, verify-sensors
    evaluation/  scripts/evaluate: errors, NEES/NIS, gating, latency, CRLB, report
    montecarlo/  scripts/montecarlo and scripts/indoor-experiments: many seeds
    launch/      scripts/launch and scripts/spy: live runs (uses common/ at most)
    mutation/    scripts/mutate: the project's own mutation check (imports none of these)

Inside the package every import is relative, and no module uses another's `_private`
name.
"""
