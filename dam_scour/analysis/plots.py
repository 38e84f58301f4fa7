"""Figures: per-run snapshots (erodible dam break) and the study figures of docs/study.md
(Fig 5/6, 7, 8, 9 styles, S(t), a map of the figure of merit, a close-up of the scour
hole). Matplotlib only; each study figure is written as PNG and PDF at journal width
(17 cm), one colour per barrier state throughout."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from dam_scour.analysis.database import case_table, figure_of_merit  # noqa
from dam_scour.case import Case, barrier_label, case_label  # noqa: E402
from dam_scour.output import run_parameters  # noqa: E402

WATER = "#3a7bd5"
BED = "#a0522d"
RIGID = "0.35"
WIDTH = 6.7  # in: a journal's full text width
STYLE = {"font.size": 8, "axes.titlesize": 8, "axes.labelsize": 8, "legend.fontsize": 7,
         "xtick.labelsize": 7, "ytick.labelsize": 7}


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


def _save(fig, out):
    """PNG (the given name) and PDF beside it; the figure is returned, closed, for a
    caller (or a test) that inspects its artists."""
    fig.savefig(out, dpi=200)
    fig.savefig(str(out).rsplit(".", 1)[0] + ".pdf")
    plt.close(fig)
    return fig


def _legend_above(fig, axes, ncol):
    """One legend for the figure, above its axes: outside every axes by construction, so
    it covers no data. Returns the top of the axes' area (for tight_layout's rect)."""
    handles, labels = {}, {}
    for ax in np.ravel(axes):
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab not in labels:
                labels[lab], handles[lab] = lab, h
    fig.legend(list(handles.values()), list(labels), loc="upper center", ncol=ncol,
               frameon=False, bbox_to_anchor=(0.5, 1.0))
    rows = -(-len(labels) // ncol)
    return 1.0 - (0.05 + 0.035 * rows) * 3.0 / fig.get_figheight()


def _smoothed(values, cells=5):
    """A profile's running mean over `cells` grid points, gaps kept: the free surface
    of the particles is jagged at the particle scale."""
    v = np.asarray(values, dtype=float)
    ok = np.isfinite(v)
    kernel = np.ones(cells)
    num = np.convolve(np.where(ok, v, 0.0), kernel, mode="same")
    den = np.convolve(ok.astype(float), kernel, mode="same")
    return np.where(ok, num / np.maximum(den, 1.0), np.nan)


def _window_text(ds):
    window = ds.attrs.get("analysis_window_s")
    if window is None:
        return "the analysis window"
    lo, hi = np.ravel(window)[:2]
    return f"the analysis window {lo:g}-{hi:g} s"


def barrier_colours(heights):
    """One colour per barrier state, the same in every figure: black for no barrier,
    then viridis from low to high barriers."""
    barriers = sorted(h for h in heights if h > 0)
    shades = plt.cm.viridis(np.linspace(0.0, 0.85, max(len(barriers), 1)))
    colours = {0.0: "k"}
    colours.update({h: shades[i] for i, h in enumerate(barriers)})
    return colours


def _ensemble_note(ds):
    k = ds.sizes.get("realization", 1)
    return (f"K = {k} realizations per case" if k > 1
            else "K = 1 realization per case: no spread measured")


def _structures(ax, ds, L, H):
    """Rigid floor up to the apron end and the barrier, drawn as grey blocks."""
    params = run_parameters(ds)
    case = Case(L, H)
    floor = float(params["floor.level"])
    end = case.apron_end(params)
    ax.fill_between([0, end], 0, floor, color=RIGID, lw=0, label="apron / barrier", zorder=3)
    if case.has_barrier:
        x0, x1, z0, z1 = case.barrier(params)
        ax.fill_between([x0, x1], z0, z1, color=RIGID, lw=0, zorder=3)
    return floor, end


ZOOM_UP, ZOOM_DOWN = 0.2, 0.8  # m of the zoomed reach before and after the apron end
ZOOM_DEPTH, ZOOM_RISE = 0.06, 0.04  # m below and above the initial bed in the zoom


def fig5_6(ds, times, out_pattern, realization=0):
    """Snapshots of one realization per case at the given times, one PNG + PDF per L:
    for each barrier state a row of the whole tank (water as its smoothed free surface)
    and below it a row zoomed on the scour reach with the bed exaggerated, so that a hole
    of a few centimetres is seen."""
    outs, figs = [], []
    one = ds.sel(realization=realization) if "realization" in ds.dims else ds
    x = ds.x.values
    with plt.rc_context(STYLE):
        for L in one.apron_length.values:
            Hs = one.barrier_height.values
            fig, axes = plt.subplots(2 * len(Hs), len(times),
                                     figsize=(WIDTH, 2.0 * len(Hs) + 0.9), squeeze=False,
                                     sharey="row")
            zooms = []
            for i, H in enumerate(Hs):
                case = one.sel(apron_length=L, barrier_height=H)
                for j, t in enumerate(times):
                    snap = _near(case, t)
                    bed = snap.bed_elevation.values
                    eta = _smoothed(snap.free_surface_elevation.values)
                    for k, ax in enumerate((axes[2 * i, j], axes[2 * i + 1, j])):
                        floor, end = _structures(ax, ds, float(L), float(H))
                        ax.fill_between(x, 0, bed, where=np.isfinite(bed), color=BED,
                                        alpha=0.8, lw=0, label="bed")
                        water = np.isfinite(eta) & (eta > np.nan_to_num(bed))
                        ax.fill_between(x, np.where(np.isfinite(bed), bed, floor), eta,
                                        where=water, color=WATER, alpha=0.35, lw=0,
                                        label="water")
                        ax.plot(x, np.where(water, eta, np.nan), color=WATER, lw=0.7)
                        ax.axhline(floor, color="k", ls="--", lw=0.6, label="initial bed")
                        if k == 0:
                            ax.set_ylim(0, 0.5)
                            ax.set_title(f"{case_label(float(L), float(H))}, "
                                         f"t = {float(snap.time):.2f} s")
                        else:
                            ax.set_xlim(end - ZOOM_UP, end + ZOOM_DOWN)
                            ax.set_ylim(floor - ZOOM_DEPTH, floor + ZOOM_RISE)
                            zooms.append(ax)
            for ax in axes[-1]:
                ax.set_xlabel("x [m]")
            for ax in axes[:, 0]:
                ax.set_ylabel("z [m]")
            top = _legend_above(fig, axes, ncol=4)
            fig.text(0.99, 0.005, f"realization {realization}; {_ensemble_note(ds)}; water: "
                     "free surface smoothed over 5 bed-grid points", ha="right",
                     va="bottom", fontsize=6)
            fig.tight_layout(rect=(0, 0.02, 1, top))
            for ax in zooms:  # the exaggeration as drawn, once the layout is final
                ratio = ((ZOOM_UP + ZOOM_DOWN) / (ZOOM_DEPTH + ZOOM_RISE)
                         * ax.bbox.height / ax.bbox.width)
                ax.text(0.01, 0.04, f"scour reach, vertical scale x {ratio:.1f}",
                        transform=ax.transAxes, fontsize=6, va="bottom")
            out = out_pattern.format(L=int(round(Case(float(L), 0.0).lengths_mm[0])))
            figs.append(_save(fig, out))
            outs.append(out)
    return outs, figs


def _band(ax, x, values, colour, label):
    """Ensemble mean line and min-max band over realization."""
    if "realization" in values.dims:
        mean = values.mean("realization")
        ax.fill_between(x, values.min("realization"), values.max("realization"),
                        color=colour, alpha=0.2, lw=0)
    else:
        mean = values
    ax.plot(x, mean, color=colour, lw=1.1, label=label)


def fig7(ds, t, out):
    """Bed profiles at time t: one panel per apron length, one line per barrier state
    (ensemble mean, band: range over realizations)."""
    Ls = ds.apron_length.values
    colours = barrier_colours(ds.barrier_height.values)
    floor = float(run_parameters(ds)["floor.level"])
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(len(Ls), 1, figsize=(WIDTH, 1.6 * len(Ls) + 0.5),
                                 squeeze=False, sharey=True)
        for ax, L in zip(axes[:, 0], Ls, strict=True):
            end = Case(float(L), 0.0).apron_end(run_parameters(ds))
            for H in ds.barrier_height.values:
                prof = _near(ds.sel(apron_length=L, barrier_height=H), t).bed_elevation
                _band(ax, ds.x, prof, colours[float(H)], barrier_label(H))
            ax.axhline(floor, color="k", ls="--", lw=0.7, label="initial bed")
            ax.axvline(end, color=RIGID, lw=0.8, ls=":", label="apron end")
            ax.set_xlim(end - 0.2, float(ds.x.max()))
            ax.set_ylabel("bed z [m]")
            ax.set_title(f"L = {L:.2f} m, t = {t:.1f} s")
        axes[-1, 0].set_xlabel("x [m]")
        top = _legend_above(fig, axes, ncol=4)
        fig.text(0.99, 0.005, "lines: ensemble mean; bands: range of the realizations; "
                 f"{_ensemble_note(ds)}", ha="right", va="bottom", fontsize=6)
        fig.tight_layout(rect=(0, 0.02, 1, top))
        return _save(fig, out)


def scour_hole_closeup(ds, t, out, upstream=0.2, downstream=0.8):
    """The scour hole at time t: bed from `upstream` m before to `downstream` m after the
    apron end, one panel per case (rows L, columns H), each with its own barrier drawn in
    the colour of its bed line."""
    Ls, Hs = ds.apron_length.values, ds.barrier_height.values
    colours = barrier_colours(Hs)
    params = run_parameters(ds)
    floor = float(params["floor.level"])
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(len(Ls), len(Hs), figsize=(WIDTH, 1.15 * len(Ls) + 0.7),
                                 squeeze=False, sharey=True)
        for i, L in enumerate(Ls):
            for j, H in enumerate(Hs):
                ax, case = axes[i, j], Case(float(L), float(H))
                end = case.apron_end(params)
                ax.fill_between([end - upstream, end], 0, floor, color=RIGID, lw=0)
                box = case.barrier(params)
                if box is not None:
                    x0, x1, z0, z1 = box
                    ax.fill_between([x0, x1], z0, z1, color=colours[float(H)], lw=0)
                prof = _near(ds.sel(apron_length=L, barrier_height=H), t).bed_elevation
                _band(ax, ds.x, prof, colours[float(H)], barrier_label(H))
                ax.axhline(floor, color="k", ls="--", lw=0.6)
                ax.set_xlim(end - upstream, end + downstream)
                ax.set_ylim(floor - 0.1, floor + 0.12)
                ax.set_title(case_label(float(L), float(H)), fontsize=6)
                if i == len(Ls) - 1:
                    ax.set_xlabel("x [m]")
            axes[i, 0].set_ylabel("z [m]")
        fig.text(0.99, 0.005, f"t = {t:.1f} s; grey: apron; the barrier in its line's colour; "
                 f"lines: ensemble mean, bands: range; {_ensemble_note(ds)}", ha="right",
                 va="bottom", fontsize=5)
        fig.tight_layout(rect=(0, 0.03, 1, 1))
        return _save(fig, out)


def scour_history(ds, out):
    """S(t) per case: one panel per L, one line per barrier state (ensemble mean, band:
    range over realizations)."""
    Ls = ds.apron_length.values
    colours = barrier_colours(ds.barrier_height.values)
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(Ls), figsize=(WIDTH, 2.5), squeeze=False,
                                 sharey=True)
        for ax, L in zip(axes[0], Ls, strict=True):
            for H in ds.barrier_height.values:
                hist = ds.max_scour_depth_history.sel(apron_length=L, barrier_height=H)
                _band(ax, ds.time, hist * 1000, colours[float(H)], barrier_label(H))
            ax.set_title(f"L = {L:.2f} m")
            ax.set_xlabel("t [s]")
            ax.grid(alpha=0.3)
        axes[0, 0].set_ylabel("max scour depth S(t) [mm]")
        top = _legend_above(fig, axes, ncol=5)
        fig.text(0.99, 0.005, "lines: ensemble mean; bands: range of the realizations; "
                 f"{_ensemble_note(ds)}", ha="right", va="bottom", fontsize=6)
        fig.tight_layout(rect=(0, 0.03, 1, top))
        return _save(fig, out)


def _fom_label(name, instant, ds=None):
    window = "the window" if ds is None else _window_text(ds)
    base = {"max_scour_depth": f"max of S(t) over {window}",
            "max_scour_depth_at_instant": "scour depth S",
            "eroded_area_at_instant": "eroded area"}.get(name, name)
    return base + (f" at t = {instant:g} s" if instant is not None else "")


def _unit_scale(name):
    return (1e4, "cm²") if "area" in name else (1000.0, "mm")


def _surface_sections(ax, surface, name, along, over, values, style_of, scale, z):
    """The response surface's mean along `along` at each value of `over`, with its
    band of +-z posterior standard deviations, in the line's colour."""
    mean = surface[f"{name}_surface_mean"]
    std = surface[f"{name}_surface_std"]
    for k, value in enumerate(values):
        m = mean.sel({over: value}, method="nearest")
        sd = std.sel({over: value}, method="nearest")
        x = _on_axis(m[along].values, along)
        colour = style_of(k, value)
        ax.plot(x, m.values * scale, "-", color=colour, lw=0.6, alpha=0.8,
                label="response surface, its 95 % band" if k == 0 else None)
        ax.fill_between(x, (m - z * sd).values * scale, (m + z * sd).values * scale,
                        color=colour, alpha=0.12, lw=0)


def _scour_lines(ds, out, along, over, best, name, instant, envelope=None, surface=None):
    """Ensemble means with their t-intervals; the optimum starred only where resolved,
    else the indistinguishable cases ringed and the figure says 'not resolved'. With an
    `envelope` (a table of apron_length, barrier_height, low, high: the least and the
    largest ensemble mean over the closure variants), a band beside each mean; with a
    `surface` (results/surface.nc), its sections through the grid's lines."""
    table = case_table(ds, name, instant, best.get("confidence", 0.95))
    scale, unit = _unit_scale(name)
    colours = barrier_colours(ds.barrier_height.values)
    markers = dict(zip(sorted(ds.apron_length.values), "osD^v", strict=False))
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(WIDTH * 0.7, 2.8))
        # the lines side by side, so that their error bars do not hide each other
        values = sorted(table[over].unique())
        step = 2.0 if along == "barrier_height" else 0.012
        dodge = {v: (k - 0.5 * (len(values) - 1)) * step for k, v in enumerate(values)}
        if surface is not None and f"{name}_surface_mean" in surface:
            _surface_sections(ax, surface, name, along, over, values,
                              lambda k, v: f"C{k}" if over == "apron_length"
                              else colours[float(v)], scale, 1.96)
        for k, (value, group) in enumerate(table.groupby(over)):
            group = group.sort_values(along)
            x = _on_axis(group[along], along) + dodge[value]
            y = group["mean"] * scale
            err = np.vstack([y - group["ci_low"] * scale, group["ci_high"] * scale - y])
            style = ({"color": f"C{k}", "marker": markers[value]} if over == "apron_length"
                     else {"color": colours[float(value)], "marker": "o"})
            label = f"L = {value:.2f} m" if over == "apron_length" else barrier_label(value)
            ax.errorbar(x, y, yerr=np.where(np.isfinite(err), err, 0.0), capsize=2, ms=4,
                        lw=1.0, label=label, **style)
            # each realization as a small point beside its mean
            samples = figure_of_merit(ds, name, instant)
            for n, ((_, row), xi) in enumerate(zip(group.iterrows(), x, strict=True)):
                v = samples.sel(apron_length=row.apron_length,
                                barrier_height=row.barrier_height).values * scale
                v = v[np.isfinite(v)]
                ax.plot(np.full(v.size, xi + 0.35 * step), v, ".", color=style["color"],
                        ms=2.5, alpha=0.7, label="realizations" if k == n == 0 else None)
        if "max_scour_depth_uncertainty" in ds and name == "max_scour_depth":
            unc = ds.max_scour_depth_uncertainty.to_dataframe().reset_index().dropna()
            if len(unc):
                merged = unc.merge(table, on=["apron_length", "barrier_height"])
                ax.errorbar(_on_axis(merged[along], along) + merged[over].map(dodge),
                            merged["mean"] * scale,
                            yerr=merged["max_scour_depth_uncertainty"] * scale, fmt="none",
                            ecolor="0.5", elinewidth=3, alpha=0.4,
                            label="discretisation uncertainty (ladder)")
        if envelope is not None and len(envelope):
            merged = envelope.merge(table, on=["apron_length", "barrier_height"])
            x = _on_axis(merged[along], along) + merged[over].map(dodge) - 0.35 * step
            ax.vlines(x, merged["low"] * scale, merged["high"] * scale, colors="0.3",
                      lw=3, alpha=0.35, label="range of the means over the closures")
        same = best.get("indistinguishable", [])
        if best.get("resolved"):
            ax.plot(_on_axis(best[along], along) + dodge[best[over]], best["value"] * scale,
                    "k*", ms=11, label="optimum (resolved)")
        elif same:
            pts = _ring_points(same, along, over, dodge, scale)
            ax.plot(pts[0], pts[1], "o", mfc="none", mec="r", ms=9,
                    label="not distinguishable from the least")
            ax.set_title("optimum not resolved", color="r")
        rec = best.get("recommended")
        if rec is not None:
            ax.plot(_on_axis(rec[along], along) + dodge[rec[over]], rec["mean"] * scale,
                    "s", mfc="none", mec="k", mew=1.2, ms=11,
                    label="recommended (the cheapest known to be as good as the best)")
        ax.set_xlabel("barrier height H [mm]" if along == "barrier_height"
                      else "apron length L [m]")
        ax.set_xticks(_on_axis(np.asarray(sorted(table[along].unique())), along))
        ax.set_ylabel(f"{_fom_label(name, instant, ds)} [{unit}]", fontsize=6)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=5, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
        pct = f"{best.get('confidence', 0.95) * 100:g} %"
        fig.text(0.99, 0.005, f"bars: {pct} t-interval of the mean; dots: the realizations; "
                 f"S over {_window_text(ds)}; {_ensemble_note(ds)}", ha="right",
                 va="bottom", fontsize=4.5)
        fig.tight_layout(rect=(0, 0.03, 1, 1))
        return _save(fig, out)


def _ring_points(cases, along, over, dodge, scale):
    """(x, y) of the given cases on a figure whose lines are side by side by `dodge`."""
    xs = [_on_axis(c[along], along) + dodge[c[over]] for c in cases]
    return xs, [c["mean"] * scale for c in cases]


def _on_axis(value, along):
    """A coordinate in the unit of its axis: barrier heights in mm, apron lengths in m."""
    return value * 1000 if along == "barrier_height" else value


def fig8(ds, best, out, name="max_scour_depth", instant=None, envelope=None, surface=None):
    """The figure of merit against barrier height, one line per apron length."""
    return _scour_lines(ds, out, "barrier_height", "apron_length", best, name, instant,
                        envelope, surface)


def fig9(ds, best, out, name="max_scour_depth", instant=None, envelope=None, surface=None):
    """The figure of merit against apron length, one line per barrier height."""
    return _scour_lines(ds, out, "apron_length", "barrier_height", best, name, instant,
                        envelope, surface)


def scour_map(ds, best, out, name="max_scour_depth", instant=None, surface=None):
    """The figure of merit over (L, H). With a `surface` (results/surface.nc): its
    posterior mean filled, its standard deviation as dashed contours, the design region
    (and the probability 0.5 line) as contours, the grid cases with their ensemble
    means and the recommended designs. Without one: a heat map of the case means, each
    cell annotated with mean +- half the confidence interval, the indistinguishable
    cases outlined."""
    if surface is not None and f"{name}_surface_mean" in surface:
        return _surface_map(ds, best, out, name, instant, surface)
    table = case_table(ds, name, instant, best.get("confidence", 0.95))
    scale, unit = _unit_scale(name)
    Ls, Hs = sorted(ds.apron_length.values), sorted(ds.barrier_height.values)
    grid = np.full((len(Ls), len(Hs)), np.nan)
    half = np.full_like(grid, np.nan)
    for _, r in table.iterrows():
        i, j = Ls.index(r.apron_length), Hs.index(r.barrier_height)
        grid[i, j] = r["mean"] * scale
        half[i, j] = 0.5 * (r.ci_high - r.ci_low) * scale
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(WIDTH / 2, 2.6))
        im = ax.imshow(grid, origin="lower", cmap="magma_r", aspect="auto")
        for i in range(len(Ls)):
            for j in range(len(Hs)):
                text = f"{grid[i, j]:.1f}" + (f"\n±{half[i, j]:.1f}" if np.isfinite(half[i, j])
                                              else "")
                ax.text(j, i, text, ha="center", va="center", fontsize=6,
                        color="w" if grid[i, j] > np.nanmean(grid) else "k")
        for c in best.get("indistinguishable", []):
            i, j = Ls.index(c["apron_length"]), Hs.index(c["barrier_height"])
            ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, ec="c", lw=1.5))
        ax.set_xticks(range(len(Hs)), [f"{h * 1000:g}" for h in Hs])
        ax.set_yticks(range(len(Ls)), [f"{v:g}" for v in Ls])
        ax.set_xlabel("barrier height H [mm]")
        ax.set_ylabel("apron length L [m]")
        fig.colorbar(im, ax=ax, label=f"ensemble mean of {_fom_label(name, instant)} "
                                      f"[{unit}]")
        ax.set_title(_fom_label(name, instant, ds), fontsize=7)
        fig.text(0.99, 0.005, f"±: half the t-interval; outlined: not distinguishable from "
                 f"the least; {_ensemble_note(ds)}", ha="right", va="bottom", fontsize=5)
        fig.tight_layout(rect=(0, 0.03, 1, 1))
        return _save(fig, out)


def _surface_map(ds, best, out, name, instant, surface):
    table = case_table(ds, name, instant, best.get("confidence", 0.95))
    scale, unit = _unit_scale(name)
    H = surface.barrier_height.values * 1000.0
    L = surface.apron_length.values
    mean = surface[f"{name}_surface_mean"].values * scale
    std = surface[f"{name}_surface_std"].values * scale
    prob = surface["probability_within_margin"].values
    level = float(surface.attrs.get("region_level", 0.9))
    margin_mm = float(surface.attrs.get("design_margin_m", 0.002)) * 1000.0
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(WIDTH * 0.6, 3.8))
        if mean.shape[0] > 1 and mean.shape[1] > 1:
            filled = ax.contourf(H, L, mean, levels=14, cmap="magma_r")
            fig.colorbar(filled, ax=ax, label=f"surface mean [{unit}]")
            lines = ax.contour(H, L, std, levels=3, colors="0.6", linewidths=0.6,
                               linestyles="dashed")
            ax.clabel(lines, fontsize=4.5, fmt="%.1f")
            if np.nanmax(prob) >= 0.5:
                ax.contour(H, L, prob, levels=[0.5], colors="c", linewidths=0.8)
            if np.nanmax(prob) >= level:
                ax.contour(H, L, prob, levels=[level], colors="c", linewidths=2.0)
        ax.plot(table.barrier_height * 1000.0, table.apron_length, "o", ms=3, mfc="w",
                mec="k", mew=0.6, label="grid cases (ensemble mean)")
        for r in table.itertuples():
            ax.annotate(f"{r.mean * scale:.1f}", (r.barrier_height * 1000.0, r.apron_length),
                        xytext=(3, 3), textcoords="offset points", fontsize=5, color="k")
        s_best = best.get("surface", {})
        if s_best:
            ax.plot(s_best["barrier_height"] * 1000.0, s_best["apron_length"], "k*", ms=9,
                    label="least point of the surface mean")
            rec = s_best.get("recommended")
            if rec is not None:
                ax.plot(rec["barrier_height"] * 1000.0, rec["apron_length"], "D", mfc="none",
                        mec="b", mew=1.2, ms=8,
                        label="recommended by the surface" + (" (interpolated)"
                                                              if rec["interpolated"] else ""))
        rec = best.get("recommended")
        if rec is not None:
            ax.plot(rec["barrier_height"] * 1000.0, rec["apron_length"], "s", mfc="none",
                    mec="k", mew=1.2, ms=10, label="recommended case of the grid")
        if np.nanmax(prob) >= level:
            ax.plot([], [], "-", color="c", lw=2.0, label=f"design region: within "
                    f"{margin_mm:g} mm of the best, p >= {level:g}")
        else:
            ax.plot([], [], " ", label=f"no design region: no design is within "
                    f"{margin_mm:g} mm of the best with p >= {level:g}")
        if np.nanmax(prob) >= 0.5:
            ax.plot([], [], "-", color="c", lw=0.8, label="within the margin, p = 0.5")
        pad_H, pad_L = 0.04 * (H.max() - H.min() or 1.0), 0.04 * (L.max() - L.min() or 1.0)
        ax.set_xlim(H.min() - pad_H, H.max() + pad_H)
        ax.set_ylim(L.min() - pad_L, L.max() + pad_L)
        ax.set_xlabel("barrier height H [mm]")
        ax.set_ylabel("apron length L [m]")
        ax.set_title(_fom_label(name, instant, ds), fontsize=7)
        fig.legend(*ax.get_legend_handles_labels(), fontsize=5, loc="lower center", ncol=2,
                   frameon=False, bbox_to_anchor=(0.5, 0.04))
        fig.text(0.99, 0.005, f"numbers: case means; dashed: the surface's posterior "
                 f"standard deviation [{unit}]; {_ensemble_note(ds)}", ha="right",
                 va="bottom", fontsize=5)
        fig.tight_layout(rect=(0, 0.2, 1, 1))
        return _save(fig, out)
