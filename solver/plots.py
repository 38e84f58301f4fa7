"""Figures: per-run snapshots (erodible dam break) and the study figures of STUDY.md
(Fig 5/6, 7, 8, 9 styles). Matplotlib only; PNG at 150 dpi."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from .database import max_scour_table  # noqa: E402

WATER = "#3a7bd5"
BED = "#a0522d"
RIGID = "0.35"


def _near(ds, t):
    return ds.sel(time=t, method="nearest")


def plot_run(path, times, out):
    """Free surface and bed of one run at the given instants, one panel each."""
    with xr.open_dataset(path) as ds:
        fig, axes = plt.subplots(len(times), 1, figsize=(9, 2.2 * len(times)), sharex=True,
                                 squeeze=False)
        for ax, t in zip(axes[:, 0], times, strict=True):
            snap = _near(ds, t)
            x = ds.x.values
            if "bed_elevation" in ds:
                bed = snap.bed_elevation.values
                ax.fill_between(x, 0, bed, color=BED, alpha=0.6, lw=0, label="bed")
                ax.plot(x, ds.bed_elevation.isel(time=0).values, "k--", lw=0.8,
                        label="initial bed")
            ax.plot(x, snap.free_surface_elevation.values, color=WATER, lw=1.2,
                    label="free surface")
            ax.set_ylabel("z [m]")
            ax.set_title(f"t = {float(snap.time):.2f} s", fontsize=9)
        axes[-1, 0].set_xlabel("x [m]")
        axes[0, 0].legend(fontsize=7, loc="upper right")
        fig.suptitle(ds.attrs.get("title", ""), fontsize=9)
        fig.tight_layout()
        fig.savefig(out, dpi=150)
        plt.close(fig)


def _structures(ax, ds, L, H):
    """Rigid floor up to the apron end and the barrier, drawn as grey blocks."""
    floor = float(ds.attrs.get("floor.level", 0.1))
    end = float(ds.attrs.get("dam.x", 1.0)) + L
    ax.fill_between([0, end], 0, floor, color=RIGID, lw=0)
    if H > 0:
        b = float(ds.attrs.get("barrier.length", 0.1))
        ax.fill_between([end - b, end], floor, floor + H, color=RIGID, lw=0)
    return floor, end


def fig5_6(ds, times, out_pattern):
    """Snapshots of free surface and bed per case at the given times; one PNG per L."""
    outs = []
    for L in ds.apron_length.values:
        Hs = ds.barrier_height.values
        fig, axes = plt.subplots(len(Hs), len(times), figsize=(5 * len(times), 1.7 * len(Hs)),
                                 sharex=True, sharey=True, squeeze=False)
        for i, H in enumerate(Hs):
            case = ds.sel(apron_length=L, barrier_height=H)
            for j, t in enumerate(times):
                ax = axes[i, j]
                snap = _near(case, t)
                floor, _ = _structures(ax, ds, float(L), float(H))
                x = ds.x.values
                bed = snap.bed_elevation.values
                ax.fill_between(x, 0, bed, color=BED, alpha=0.7, lw=0)
                ax.fill_between(x, np.where(np.isfinite(bed), bed, floor),
                                snap.free_surface_elevation.values,
                                where=np.isfinite(snap.free_surface_elevation.values),
                                color=WATER, alpha=0.5, lw=0)
                ax.axhline(floor, color="k", ls="--", lw=0.6)
                label = f"H = {H * 1000:.0f} mm" if H > 0 else "no barrier"
                ax.set_title(f"L = {L:.2f} m, {label}, t = {float(snap.time):.2f} s", fontsize=8)
                ax.set_ylim(0, 0.45)
        for ax in axes[-1]:
            ax.set_xlabel("x [m]")
        for ax in axes[:, 0]:
            ax.set_ylabel("z [m]")
        fig.tight_layout()
        out = out_pattern.format(L=int(round(L * 1000)))
        fig.savefig(out, dpi=120)
        plt.close(fig)
        outs.append(out)
    return outs


def fig7(ds, t, out):
    """Bed profiles at time t: one panel per apron length, one line per barrier state."""
    Ls = ds.apron_length.values
    fig, axes = plt.subplots(len(Ls), 1, figsize=(8, 2.6 * len(Ls)), squeeze=False)
    floor = float(ds.attrs.get("floor.level", 0.1))
    for ax, L in zip(axes[:, 0], Ls, strict=True):
        end = float(ds.attrs.get("dam.x", 1.0)) + L
        for H in ds.barrier_height.values:
            prof = _near(ds.sel(apron_length=L, barrier_height=H), t).bed_elevation
            label = f"H = {H * 1000:.0f} mm" if H > 0 else "no barrier"
            ax.plot(ds.x, prof, lw=1.2, label=label)
        ax.axhline(floor, color="k", ls="--", lw=0.8, label="initial bed")
        ax.axvline(end, color=RIGID, lw=0.8, ls=":")
        ax.set_xlim(end - 0.2, float(ds.x.max()))
        ax.set_ylabel("bed z [m]")
        ax.set_title(f"L = {L:.2f} m, t = {t:.1f} s (apron end dotted)", fontsize=9)
    axes[0, 0].legend(fontsize=7, ncol=3)
    axes[-1, 0].set_xlabel("x [m]")
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def _on_axis(value, along):
    """A coordinate in the unit of its axis: barrier heights in mm, apron lengths in m."""
    return value * 1000 if along == "barrier_height" else value


def _scour_lines(ds, out, along, over, best, refined=None):
    """refined: optional rows (apron_length, barrier_height, max_scour_depth,
    uncertainty, dp) of a finer resolution, drawn as open diamonds with their bars."""
    table = max_scour_table(ds)
    fig, ax = plt.subplots(figsize=(6, 4))
    for value, group in table.groupby(over):
        group = group.sort_values(along)
        x = _on_axis(group[along], along)
        y = group["max_scour_depth"] * 1000
        yerr = group.get("max_scour_depth_uncertainty")
        label = (f"L = {value:.2f} m" if over == "apron_length"
                 else (f"H = {value * 1000:.0f} mm" if value > 0 else "no barrier"))
        if yerr is not None and np.isfinite(yerr).any():
            ax.errorbar(x, y, yerr=yerr * 1000, marker="o", capsize=3, label=label)
        else:
            ax.plot(x, y, marker="o", label=label)
    if refined is not None and len(refined):
        rx = _on_axis(refined[along], along)
        dps = ", ".join(f"{d * 1000:g}" for d in sorted(set(refined["dp"])))
        ax.errorbar(rx, refined["max_scour_depth"] * 1000,
                    yerr=refined["uncertainty"] * 1000, fmt="D", mfc="none", color="k",
                    capsize=3, label=f"ladder, finest dp = {dps} mm (GCI)")
    ax.plot(_on_axis(best[along], along), best["max_scour_depth"] * 1000, "k*", ms=14,
            label="optimum")
    ax.set_xlabel("barrier height H [mm]" if along == "barrier_height" else "apron length L [m]")
    ax.set_ylabel("maximum scour depth [mm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def fig8(ds, best, out, refined=None):
    """Maximum scour depth against barrier height, one line per apron length."""
    _scour_lines(ds, out, "barrier_height", "apron_length", best, refined)


def fig9(ds, best, out, refined=None):
    """Maximum scour depth against apron length, one line per barrier height."""
    _scour_lines(ds, out, "apron_length", "barrier_height", best, refined)
