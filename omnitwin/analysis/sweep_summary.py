"""A sweep's summary: DIR/summary.md and one figure per varied key (DIR/plots/KEY.png).

For each varied key and value (and engine, parameter set), over the runs that finished (ok or
diverged; failed runs are counted apart):

- delivery rate: every tracked package ends within DELIVERY_TOLERANCE_M of its path
  (``final_path_error_m``); a diverged run is not delivered;
- collision rate: at least one box-box or box-obstacle overlap (``collisions`` > 0);
- convergence time p50 and p90: per run, the latest package's convergence time, a run that
  never converged counting as infinitely late.

Rates carry a 95 % Wilson score interval; percentiles a 95 % distribution-free order-statistic
interval (the ranks from the binomial distribution of the number of samples below the quantile),
which needs no assumption on the distribution and stays valid with never-converged runs (inf).
"""

from __future__ import annotations

import io
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from scipy.stats import binom

from omnitwin.io.atomic import write_atomic
from omnitwin.io.paths import output_path
from omnitwin.scenario.expect import DELIVERY_TOLERANCE_M

Z_95 = 1.959963984540054
UNITS = {"_m": "m", "_kg": "kg", "_s": "s", "_hz": "Hz", "_v": "V", "_rad": "rad", "_m_per_s": "m/s", "_m_per_s2": "m/s²"}


def wilson(k: int, n: int, z: float = Z_95) -> tuple[float, float]:
    """Wilson score interval of a proportion k/n."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


def quantile_ci(samples: list[float], q: float, level: float = 0.95) -> tuple[float, float, float]:
    """(estimate, low, high) of the q-quantile: the nearest-rank order statistic, and the order
    statistics whose ranks bound it with probability >= level (binomial ranks; inf beyond the data)."""
    x = sorted(samples)
    n = len(x)
    if n == 0:
        return (math.nan, math.nan, math.nan)
    estimate = x[max(0, math.ceil(q * n) - 1)]
    alpha = 1.0 - level
    lo_rank = int(binom.ppf(alpha / 2, n, q))  # P(B < lo_rank) <= alpha/2: x(lo_rank) is below the quantile
    hi_rank = int(binom.ppf(1 - alpha / 2, n, q)) + 1
    low = x[lo_rank - 1] if lo_rank >= 1 else -math.inf
    high = x[hi_rank - 1] if hi_rank <= n else math.inf
    return (estimate, low, high)


@dataclass
class Group:
    n: int
    failed: int
    delivered: int
    collided: int
    convergence_s: list[float]


def _packages(row: dict) -> list[str]:
    return sorted({k.split(".", 1)[0] for k in row if k.endswith(".final_path_error_m") and row[k] is not None})


def _delivered(row: dict) -> bool:
    names = _packages(row)
    return row["status"] == "ok" and bool(names) and all(row[f"{p}.final_path_error_m"] <= DELIVERY_TOLERANCE_M for p in names)


def _convergence(row: dict) -> float:
    times = [row.get(f"{p}.convergence_time_s") for p in _packages(row)]
    return math.inf if not times or any(t is None or (isinstance(t, float) and math.isnan(t)) for t in times) else max(t for t in times if t is not None)


def group_rows(rows: list[dict], key: str | None) -> dict[tuple, Group]:
    groups: dict[tuple, Group] = {}
    for row in rows:
        label = (row["engine"], row.get("parameter_set"), row.get(key) if key else row["scenario"])
        g = groups.setdefault(label, Group(0, 0, 0, 0, []))
        if row["status"] == "failed":
            g.failed += 1
            continue
        g.n += 1
        g.delivered += _delivered(row)
        g.collided += bool(row.get("collisions"))
        g.convergence_s.append(_convergence(row))
    return groups


def _rate(k: int, n: int) -> str:
    lo, hi = wilson(k, n)
    return f"{k}/{n} = {k / n:.2f} [{lo:.2f}, {hi:.2f}]" if n else "-"


def _pct(samples: list[float], q: float) -> str:
    est, lo, hi = quantile_ci(samples, q)
    return "-" if math.isnan(est) else f"{est:.2f} [{lo:.2f}, {hi:.2f}]"


def _value_key(value: Any) -> tuple:
    return (0, value, "") if isinstance(value, (int, float)) and not isinstance(value, bool) else (1, 0, str(value))


def markdown(rows: list[dict], varied: list[str], title: str) -> str:
    failed = sum(r["status"] == "failed" for r in rows)
    diverged = sum(r["status"] == "diverged" for r in rows)
    lines = [
        f"# Sweep {title}",
        "",
        f"{len(rows)} runs: {len(rows) - failed - diverged} ok, {diverged} diverged, {failed} failed.",
        f"Delivered: every package ends within {DELIVERY_TOLERANCE_M} m of its path (final_path_error_m). "
        "Rates: k/n = rate [95 % Wilson interval]. Convergence [s]: the run's latest package; p50 and p90 "
        "[95 % distribution-free order-statistic interval]; inf = never converged.",
    ]
    for key in varied if varied else [None]:
        lines += ["", f"## {'`' + key + '`' if key else 'by scenario'}", ""]
        lines += [f"| engine | parameters | {key or 'scenario'} | runs | failed | delivery rate | collision rate | convergence p50 [s] | convergence p90 [s] |"]
        lines += ["|---|---|---|---|---|---|---|---|---|"]
        groups = group_rows(rows, key)
        for (engine, pset, value), g in sorted(groups.items(), key=lambda kv: (kv[0][0], str(kv[0][1]), _value_key(kv[0][2]))):
            lines.append(
                f"| {engine} | {pset} | {value} | {g.n} | {g.failed} | {_rate(g.delivered, g.n)} | {_rate(g.collided, g.n)} "
                f"| {_pct(g.convergence_s, 0.5)} | {_pct(g.convergence_s, 0.9)} |"
            )
    return "\n".join(lines) + "\n"


def axis_label(key: str) -> str:
    leaf = key.rsplit(".", 1)[-1]
    for suffix in sorted(UNITS, key=len, reverse=True):
        if leaf.endswith(suffix):
            return f"{key} [{UNITS[suffix]}]"
    return key


def _errorbar(ax, xs, estimates, lows, highs, label: str) -> None:
    finite = [i for i, e in enumerate(estimates) if math.isfinite(e)]
    x = [xs[i] for i in finite]
    e = [estimates[i] for i in finite]
    # clamped at 0: a Wilson bound of a 100 % rate can round to just under the estimate
    lo = [max(0.0, e[j] - (lows[i] if math.isfinite(lows[i]) else e[j])) for j, i in enumerate(finite)]
    hi = [max(0.0, (highs[i] if math.isfinite(highs[i]) else e[j]) - e[j]) for j, i in enumerate(finite)]
    ax.errorbar(x, e, yerr=[lo, hi], marker="o", capsize=3, label=label)


def plot_key(rows: list[dict], key: str, path: Path) -> None:
    """Delivery rate, collision rate and convergence p50/p90 against one varied key, one line per engine and parameter set."""
    groups = group_rows(rows, key)
    values = sorted({label[2] for label in groups}, key=_value_key)
    numeric = all(_value_key(v)[0] == 0 for v in values)
    fig = Figure(figsize=(13, 4), layout="constrained")
    FigureCanvasAgg(fig)  # the Agg canvas: no GUI, no pyplot state
    axes = fig.subplots(1, 3)
    for engine, pset in sorted({label[:2] for label in groups}, key=str):
        present = [v for v in values if (engine, pset, v) in groups and groups[(engine, pset, v)].n]
        xs = present if numeric else [values.index(v) for v in present]
        gs = [groups[(engine, pset, v)] for v in present]
        for ax, attr in ((axes[0], "delivered"), (axes[1], "collided")):
            ci = [wilson(getattr(g, attr), g.n) for g in gs]
            _errorbar(ax, xs, [getattr(g, attr) / g.n for g in gs], [c[0] for c in ci], [c[1] for c in ci], f"{engine}, {pset}")
        for q in (0.5, 0.9):
            est = [quantile_ci(g.convergence_s, q) for g in gs]
            _errorbar(axes[2], xs, [e[0] for e in est], [e[1] for e in est], [e[2] for e in est], f"{engine}, {pset}, p{round(q * 100)}")
    titles = (f"delivery (final path error <= {DELIVERY_TOLERANCE_M} m)", "collision (any overlap)", "convergence time")
    for ax, title, ylabel in zip(axes, titles, ("rate (95 % Wilson)", "rate (95 % Wilson)", "time [s] (95 % order-statistic)"), strict=True):
        ax.set_title(title)
        ax.set_xlabel(axis_label(key))
        ax.set_ylabel(ylabel)
        if not numeric:
            ax.set_xticks(range(len(values)), [str(v) for v in values])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylim(-0.05, 1.05)
    axes[1].set_ylim(-0.05, 1.05)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    write_atomic(path, buf.getvalue())


def write_summary(rows: list[dict], varied: list[str], out_dir: Path, title: str) -> list[Path]:
    """summary.md and the plots; returns the paths written."""
    written = [output_path(out_dir, "summary.md")]
    write_atomic(written[0], markdown(rows, varied, title).encode())
    finished = [r for r in rows if r["status"] != "failed"]
    if varied and finished:
        output_path(out_dir, "plots").mkdir(exist_ok=True)
        for key in varied:
            path = output_path(out_dir, "plots", f"{re.sub(r'[^A-Za-z0-9_.-]', '_', key)}.png")
            plot_key(finished, key, path)
            written.append(path)
    return written
