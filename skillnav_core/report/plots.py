"""The report's charts, drawn with matplotlib (Agg backend) and returned as PNG bytes.

matplotlib is imported only when a chart is drawn, so the rest of SkillNav
works without it; :func:`pyplot` raises a :class:`ReportError` that says
how to install it.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from typing import Any

import numpy as np

from skillnav_core.eval.summary import OUTCOMES
from skillnav_core.report.merge import Configuration, ReportError
from skillnav_core.report.tables import OUTCOME_NAMES, Comparison, SkillTimeline

__all__ = [
    "OUTCOME_COLORS",
    "activation_chart",
    "failure_chart",
    "png_bytes",
    "pyplot",
    "sr_spl_chart",
]

OUTCOME_COLORS = {
    "success": "#2e8b57",
    "false_positive": "#e6862e",
    "max_steps": "#7f8fa6",
    "error": "#c0392b",
}
_DPI = 110


def pyplot() -> Any:
    """``matplotlib.pyplot`` on the Agg backend (no display needed)."""
    try:
        import matplotlib
    except ModuleNotFoundError:
        raise ReportError(
            "plots and episode pictures need matplotlib: `pip install matplotlib` "
            "(or pass --no-plots --episodes none)"
        ) from None
    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def png_bytes(fig: Any) -> bytes:
    """Render and close a figure."""
    plt = pyplot()
    buf = io.BytesIO()
    # A fixed creation date keeps the PNGs (and so the HTML) identical from run to run.
    fig.savefig(buf, format="png", dpi=_DPI, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def _wrap(label: str, width: int = 18) -> str:
    words, lines, cur = label.split(" "), [], ""
    for w in words:
        if cur and len(cur) + 1 + len(w) > width:
            lines.append(cur)
            cur = w
        else:
            cur = f"{cur} {w}".strip()
    lines.append(cur)
    return "\n".join(lines)


def sr_spl_chart(comparisons: Sequence[Comparison]) -> bytes:
    """Grouped bars of SR and SPL per configuration with their 95% bootstrap intervals."""
    plt = pyplot()
    n = len(comparisons)
    fig, ax = plt.subplots(figsize=(max(5.5, 1.6 * n + 2.5), 4.0))
    x = np.arange(n)
    width = 0.38
    for offset, metric, color in ((-width / 2, "sr", "#3b6fb6"), (width / 2, "spl", "#8fb3e0")):
        ivs = [getattr(c, metric) for c in comparisons]
        est = np.array([iv.estimate if iv.n else 0.0 for iv in ivs])
        err = np.array([[e - iv.low, iv.high - e] if iv.n else [0, 0] for e, iv in zip(est, ivs)])
        bars = ax.bar(
            x + offset,
            est,
            width,
            color=color,
            label=metric.upper() + " %",
            yerr=err.T,
            capsize=4,
            ecolor="#333",
        )
        for bar, iv in zip(bars, ivs):
            ax.annotate(
                f"{bar.get_height():.1f}",
                (bar.get_x() + bar.get_width() / 2, iv.high),
                xytext=(0, 3),
                textcoords="offset points",
                ha="center",
                fontsize=8,
            )
    ax.set_xticks(x, [_wrap(c.label) for c in comparisons])
    top = max(
        [c.sr.high for c in comparisons if c.sr.n]
        + [c.spl.high for c in comparisons if c.spl.n]
        + [10.0]
    )
    ax.set_ylim(0, min(105.0, top * 1.15 + 2))
    ax.set_ylabel("percent of episodes")
    ax.set_title("Success rate and SPL by configuration (95% bootstrap CI)")
    ax.legend(loc="upper right", frameon=False)
    ax.grid(axis="y", alpha=0.3)
    ax.set_axisbelow(True)
    return png_bytes(fig)


def failure_chart(configs: Sequence[Configuration]) -> bytes:
    """Horizontal stacked bars: share of each outcome per configuration."""
    plt = pyplot()
    n = len(configs)
    fig, ax = plt.subplots(figsize=(8.0, 1.0 + 0.65 * n))
    y = np.arange(n)[::-1]
    left = np.zeros(n)
    for outcome in OUTCOMES:
        counts = np.array([c.summary["outcomes"][outcome] for c in configs], dtype=float)
        totals = np.array([max(c.summary["episodes"], 1) for c in configs], dtype=float)
        share = 100.0 * counts / totals
        ax.barh(
            y,
            share,
            left=left,
            color=OUTCOME_COLORS[outcome],
            label=OUTCOME_NAMES[outcome],
            edgecolor="white",
            height=0.6,
        )
        for yi, lft, s, k in zip(y, left, share, counts):
            if s >= 7:  # a label in a thinner segment would not fit
                ax.text(
                    lft + s / 2,
                    yi,
                    f"{int(k)}",
                    ha="center",
                    va="center",
                    color="white",
                    fontsize=9,
                    fontweight="bold",
                )
        left += share
    ax.set_yticks(y, [c.label for c in configs])
    ax.set_xlim(0, 100)
    ax.set_xlabel("percent of episodes (numbers in the bars: episodes)")
    ax.set_title("Episode outcomes by configuration")
    ax.legend(ncols=4, loc="upper center", bbox_to_anchor=(0.5, -0.22 - 0.12 / n), frameon=False)
    return png_bytes(fig)


def activation_chart(timelines: Sequence[SkillTimeline]) -> bytes:
    """Per configuration, the fraction of steps at each step index in which each skill fired."""
    plt = pyplot()
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from matplotlib.ticker import MaxNLocator

    shown = [tl for tl in timelines if tl.reached.size]
    n = max(1, len(shown))
    fig, axes = plt.subplots(n, 1, figsize=(8.0, 0.6 + 2.4 * n), sharex=True, squeeze=False)
    skills = sorted({k for tl in shown for k in tl.fired})
    cmap = plt.get_cmap("tab10")
    colors = {k: cmap(i % 10) for i, k in enumerate(skills)}
    for ax, tl in zip(axes[:, 0], shown):
        t = np.arange(tl.reached.size)
        for name in tl.fired:
            ax.plot(
                t,
                100.0 * tl.fraction(name),
                marker="o",
                ms=3,
                lw=1.6,
                color=colors[name],
                label=name,
            )
        if not tl.fired:
            ax.text(
                0.5,
                0.5,
                "no skill fired",
                transform=ax.transAxes,
                ha="center",
                va="center",
                color="#777",
            )
        ax.set_ylim(-3, 103)
        ax.set_ylabel("% of steps")
        ax.set_title(
            f"{tl.label}  ({tl.episodes_with_logs} episodes with step logs)",
            fontsize=10,
            loc="left",
        )
        ax.grid(alpha=0.3)
        twin = ax.twinx()
        twin.fill_between(t, tl.reached, step="mid", color="#bbb", alpha=0.25, lw=0)
        twin.set_ylabel("episodes at step", color="#888", fontsize=8)
        twin.tick_params(axis="y", colors="#888", labelsize=7)
        twin.set_ylim(0, max(1, int(tl.reached.max())) * 1.05)
        twin.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_zorder(twin.get_zorder() + 1)
        ax.patch.set_visible(False)
    if not shown:
        axes[0, 0].text(
            0.5,
            0.5,
            "no step logs (eval.step_logs=false?)",
            ha="center",
            va="center",
            transform=axes[0, 0].transAxes,
        )
    axes[-1, 0].set_xlabel("step index t")
    fig.suptitle(
        "Skill activations per step (share of the episodes at step t in which it fired)",
        fontsize=11,
    )
    if skills:
        # Proxies, because a skill may fire in one configuration's panel only.
        handles: list[Any] = [
            Line2D([], [], color=colors[k], marker="o", ms=3, label=k) for k in skills
        ]
        handles.append(Patch(color="#bbb", alpha=0.4, label="episodes at step t (right axis)"))
        fig.legend(
            handles=handles,
            loc="lower center",
            ncols=min(4, len(handles)),
            bbox_to_anchor=(0.5, -0.06 / n),
            frameon=False,
        )
    fig.tight_layout()
    return png_bytes(fig)
