"""Evaluation of the estimators in a log (scripts/evaluate): error statistics, NEES and NIS,
gating, latency, the Cramer-Rao bound, the printed tables, the Markdown report, TUM export."""
