"""Monte Carlo over seeds: generate, replay and evaluate many runs, then statistics over the
runs (scripts/montecarlo, scripts/montecarlo tables, scripts/indoor-experiments)."""
