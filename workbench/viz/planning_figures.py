"""Figures of the planning studies (paper 003 Fig. 18, 20, 21; paper 002 pose uncertainty)."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure


def quality_surfaces(surfaces: dict[str, pd.DataFrame], title: str) -> Figure:
    """Fig. 21: quality surfaces over thumb pitch (rows) and thumb flexion (columns), one 3-D panel each.

    Parameters
    ----------
    surfaces
        Label -> pivot table (index ``theta33_deg``, columns ``theta3_deg``),
        e.g. :meth:`workbench.sim.SearchResult.surface` of epsilon and volume.
    title
        Figure title.
    """
    fig = Figure(figsize=(4.4 * len(surfaces), 4.2), layout="constrained")
    for k, (label, surface) in enumerate(surfaces.items()):
        ax = fig.add_subplot(1, len(surfaces), k + 1, projection="3d")
        flexion, pitch = np.meshgrid(surface.columns.to_numpy(float), surface.index.to_numpy(float))
        ax.plot_surface(
            pitch, flexion, surface.to_numpy(float), cmap="viridis", linewidth=0, antialiased=True
        )
        ax.set_xlabel("thumb pitch θ33 (deg)", fontsize=8)
        ax.set_ylabel("thumb flexion θ3 (deg)", fontsize=8)
        ax.set_zlabel(label, fontsize=8)
        ax.set_title(label, fontsize=9)
        ax.tick_params(labelsize=6)
        ax.set_box_aspect(None, zoom=0.85)  # the z labels of neighbouring panels apart
        ax.view_init(elev=30, azim=-60 + 90 * k)
    fig.suptitle(title)
    return fig


def robustness_curves(
    table: pd.DataFrame, error: str, xlabel: str, *, scale: float = 1.0, stable_epsilon: float = 0.1
) -> Figure:
    """Fig. 18 / 20: epsilon of each object's planned grasp against the error, with the stability line.

    Parameters
    ----------
    table
        Long table with columns ``object``, ``error`` and ``epsilon``.
    error
        Column of the error.
    xlabel
        Axis label.
    scale
        Factor applied to the error for display (100 for %, 1000 for mm).
    stable_epsilon
        Epsilon at which a grasp counts as stable (drawn dashed).
    """
    fig = Figure(figsize=(5.5, 3.8), layout="constrained")
    ax = fig.subplots()
    for name, rows in table.groupby("object", sort=False):
        ax.plot(rows[error] * scale, rows["epsilon"], "o-", ms=3, label=name)
    ax.axhline(stable_epsilon, color="k", ls="--", lw=0.8, label=f"stable (ε ≥ {stable_epsilon:g})")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("epsilon quality")
    ax.legend(fontsize=8)
    return fig


def planner_comparison(table: pd.DataFrame) -> Figure:
    """Best epsilon and thumb distance from the demonstration, thumb-constrained against unconstrained.

    Parameters
    ----------
    table
        One row per object and grasp type with ``label``, ``best_epsilon``,
        ``baseline_best_epsilon``, ``type_baseline_best_epsilon`` (the baseline of the
        row's robot grasp type), ``thumb_offset_mm`` and ``baseline_thumb_offset_mm``.
    """
    fig = Figure(figsize=(9, 6), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    x = np.arange(len(table))
    bars = {
        "best epsilon": (
            ("best_epsilon", "thumb-constrained (003)", "tab:blue"),
            ("type_baseline_best_epsilon", "same grasp type, thumb anywhere", "tab:olive"),
            ("baseline_best_epsilon", "unconstrained (002 Fig. 7)", "tab:gray"),
        ),
        "thumb to demonstration (mm)": (
            ("thumb_offset_mm", "thumb-constrained (003)", "tab:blue"),
            ("baseline_thumb_offset_mm", "unconstrained (002 Fig. 7)", "tab:gray"),
        ),
    }
    for ax, (label, series) in zip(axes, bars.items()):
        width = 0.8 / len(series)
        for k, (column, name, color) in enumerate(series):
            ax.bar(
                x + (k - (len(series) - 1) / 2) * width,
                table[column],
                width,
                color=color,
                label=name,
            )
        ax.set_ylabel(label)
        ax.legend(fontsize=8, ncol=len(series), loc="lower left", bbox_to_anchor=(0.0, 1.0))
    axes[1].set_xticks(
        x, table["label"], rotation=60, ha="right", rotation_mode="anchor", fontsize=7
    )
    return fig


def success_rates(summary: pd.DataFrame) -> Figure:
    """Per grasp: share of samples in force closure, lifted, and meeting every threshold, with intervals.

    Parameters
    ----------
    summary
        One row per grasp with ``label``, ``p_force_closure``, ``lift_rate`` and
        ``success_rate``, each with its interval ``<rate>_low`` and ``<rate>_high``
        (e.g. Wilson score intervals), and ``nominal_success`` (the grasp meets every
        threshold at the nominal pose); grasps that do not are marked with a cross.
    """
    fig = Figure(figsize=(9, 4.2), layout="constrained")
    ax = fig.subplots()
    x = np.arange(len(summary))
    for offset, column, label in (
        (-0.27, "p_force_closure", "force closure"),
        (0.0, "lift_rate", "lifted"),
        (0.27, "success_rate", "all thresholds"),
    ):
        rate = summary[column].to_numpy(float)
        error = [rate - summary[f"{column}_low"], summary[f"{column}_high"] - rate]
        ax.bar(x + offset, rate, 0.27, yerr=error, capsize=2, label=label)
    failed = ~summary["nominal_success"].to_numpy(bool)
    if failed.any():
        ax.scatter(
            x[failed],
            np.full(failed.sum(), 1.08),
            marker="x",
            color="black",
            label="fails at the nominal pose",
        )
    ax.set_xticks(x, summary["label"], rotation=60, ha="right", rotation_mode="anchor", fontsize=7)
    ax.set_ylim(0, 1.12)
    ax.set_ylabel("share of samples (95 % interval)")
    fig.legend(*ax.get_legend_handles_labels(), fontsize=8, loc="outside right upper")
    return fig


def pose_error_outcomes(samples: pd.DataFrame, labels: list[str]) -> Figure:
    """The sampled planar position errors of each grasp (mm), coloured by success, marker size by |phi|.

    Parameters
    ----------
    samples
        Sample rows with ``label``, ``x_m``, ``y_m``, ``phi_rad`` and ``success``.
    labels
        Grasps to draw, one panel each.
    """
    n = len(labels)
    cols = min(n, 4)
    rows = int(np.ceil(n / cols))
    fig = Figure(figsize=(2.2 * cols, 2.3 * rows), layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    for ax, label in zip(axes, labels):
        s = samples[samples["label"] == label]
        colors = np.where(s["success"].to_numpy(bool), "tab:green", "tab:red")
        ax.scatter(
            s["x_m"] * 1e3,
            s["y_m"] * 1e3,
            s=8 + 4 * np.degrees(np.abs(s["phi_rad"])),
            c=colors,
            alpha=0.7,
        )
        ax.set_title(label, fontsize=7)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=6)
    for ax in axes[n:]:
        ax.set_visible(False)
    fig.supxlabel(
        "x, y error (mm); green: success, red: failure; larger: larger rotation error", fontsize=8
    )
    return fig
