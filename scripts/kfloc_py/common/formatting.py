"""Text of the printed tables: Markdown pipe tables and the cell formats every tool uses
(a number or "-", an interval, a mean with its confidence interval), so that the
evaluation, the Monte Carlo summaries and docs/results.md print numbers the same way."""
from __future__ import annotations


def markdown_table(rows) -> str:
    """Rows of strings (the first is the header) as a Markdown table with aligned columns."""
    w = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["| " + " | ".join(c.ljust(w[i]) for i, c in enumerate(r)) + " |" for r in rows]
    lines.insert(1, "|" + "|".join("-" * (x + 2) for x in w) + "|")
    return "\n".join(lines)


def format_value(v, digits: int = 4) -> str:
    """A number with `digits` decimals; "-" when there is none."""
    return "-" if v is None else f"{v:.{digits}f}"


def format_interval(v, digits: int = 3) -> str:
    """[lo, hi]; "-" when the interval is missing or could not be computed."""
    return "-" if not v or v[0] is None else f"[{v[0]:.{digits}f}, {v[1]:.{digits}f}]"


def format_mean_ci(s: dict, digits: int = 4, scale: float = 1.0) -> str:
    """"mean [lo, hi]" of a t-interval summary ({"mean", "ci"}, montecarlo.run_statistics),
    each multiplied by `scale` (100 for percent); the mean alone when one run gives no
    interval, "-" without a mean."""
    if not s or s.get("mean") is None:
        return "-"
    lo, hi = s["ci"]
    m = s["mean"] * scale
    return f"{m:.{digits}f}" + ("" if lo is None else f" [{lo * scale:.{digits}f}, {hi * scale:.{digits}f}]")
