"""The response surface of a figure of merit over the design space (L, H).

Every run of a study is a point on one surface S(L, H): a neighbouring case carries
information about its neighbour. The surface is a Gaussian process (scikit-learn's
GaussianProcessRegressor) fitted to the case means, each with the noise of its mean,
s^2 / K, where s^2 is the realizations' variance pooled over the cases (the noise is
measured, not fitted). The signal kernel is a constant times an anisotropic squared
exponential over the grid's box scaled to [0, 1]; `method: quadratic` uses the kernel
(c + x.x')^2 instead, a Bayesian quadratic regression: the documented lower-order
fallback. The posterior of the mean surface is sampled jointly on a fine grid; each draw
gives a least point, hence the optimum's interval, the probability that the optimum
lies in each grid case's cell, and the design region (docs/uncertainty.md).
"""

import datetime
import logging
import math
import warnings
from dataclasses import dataclass

import numpy as np
import xarray as xr
from scipy import stats
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, DotProduct, WhiteKernel

from dam_scour.analysis.database import figure_of_merit, structure_cost
from dam_scour.analysis.ensemble import case_samples, pooled_variance
from dam_scour.analysis.numbers import decimals
from dam_scour.errors import InputError

MM = 1000.0  # the surface is fitted in mm, so that its kernel bounds read in mm^2
METHODS = ("gp", "quadratic")
# the squared exponential's length scales, in units of the grid's span: down to a tenth,
# so that a jump between neighbouring cases (a quarter of the span apart in H) can be
# followed, up to ten spans (a plane)
LENGTH_SCALE_BOUNDS = (0.1, 10.0)
SIGNAL_BOUNDS_MM2 = (1e-2, 1e4)


@dataclass
class Surface:
    """A fitted surface; lengths in m in and out."""

    gp: GaussianProcessRegressor
    box: np.ndarray          # [[L_min, L_max], [H_min, H_max]] of the cases
    offset_mm: float         # the mean of the case means, subtracted before the fit
    noise_var: float         # m^2: one realization's variance (pooled, or fitted for K = 1)
    noise_dof: int           # its degrees of freedom (0: fitted, no spread measured)
    cases: list              # [(L, H)]
    means: np.ndarray        # m: the case means
    sizes: np.ndarray        # realizations per case
    method: str

    def scaled(self, L, H):
        span = np.where(self.box[:, 1] > self.box[:, 0], self.box[:, 1] - self.box[:, 0], 1.0)
        return np.column_stack([(np.asarray(L, float) - self.box[0, 0]) / span[0],
                                (np.asarray(H, float) - self.box[1, 0]) / span[1]])

    def predict(self, L, H):
        """Posterior mean and standard deviation (m) of the mean surface at the points."""
        mean, std = self.gp.predict(self.scaled(L, H), return_std=True)
        return (mean + self.offset_mm) / MM, std / MM

    def draws(self, L, H, n, seed=0):
        """n joint draws (n, points) of the mean surface at the points, in m."""
        mean, cov = self.gp.predict(self.scaled(L, H), return_cov=True)
        rng = np.random.default_rng(seed)
        # eigen-decomposition: the covariance of a smooth surface on a fine grid is
        # singular to round-off, which a Cholesky factor refuses
        w, v = np.linalg.eigh(0.5 * (cov + cov.T))
        root = v * np.sqrt(np.clip(w, 0.0, None))
        z = rng.standard_normal((n, w.size))
        return (mean + self.offset_mm + z @ root.T) / MM

    @property
    def kernel_text(self):
        return str(self.gp.kernel_)

    @property
    def length_scales(self):
        """{"apron_length": ..., "barrier_height": ...} of the squared exponential, in
        units of the grid's span; None for the quadratic fallback."""
        rbf = [k for k in (getattr(self.gp.kernel_, "k1", None),
                           getattr(self.gp.kernel_, "k2", None)) if isinstance(k, RBF)]
        if not rbf:
            return None
        scales = np.broadcast_to(np.asarray(rbf[0].length_scale, float), (2,))
        return {"apron_length": float(scales[0]), "barrier_height": float(scales[1])}


def _signal_kernel(method, variance_mm2):
    if method == "quadratic":
        return DotProduct(1.0, (1e-2, 1e2)) ** 2 \
            * ConstantKernel(max(variance_mm2, 1.0), SIGNAL_BOUNDS_MM2)
    return ConstantKernel(max(variance_mm2, 1.0), SIGNAL_BOUNDS_MM2) \
        * RBF([0.5, 0.5], LENGTH_SCALE_BOUNDS)


def _regressor(kernel, alpha, optimize, seed):
    return GaussianProcessRegressor(kernel, alpha=alpha, normalize_y=False,
                                    optimizer="fmin_l_bfgs_b" if optimize else None,
                                    n_restarts_optimizer=4 if optimize else 0,
                                    random_state=seed)


def _fit(gp, X, y):
    with warnings.catch_warnings():
        # a length scale at its bound (a plane, or a jump) is an answer, not a fault
        warnings.simplefilter("ignore", ConvergenceWarning)
        return gp.fit(X, y)


def fit_surface(samples, method="gp", seed=0) -> Surface:
    """Fit the surface to {(L, H): realizations (m)} (ensemble.case_samples)."""
    if method not in METHODS:
        raise InputError("surface.method", f"'{method}' is not one of {', '.join(METHODS)}")
    cases = sorted(samples)
    if len(cases) < 2:
        raise InputError("grid", "a response surface needs at least two cases")
    means = np.array([samples[c].mean() for c in cases])
    sizes = np.array([samples[c].size for c in cases])
    L, H = np.array(cases).T
    box = np.array([[L.min(), L.max()], [H.min(), H.max()]])
    surface = Surface(None, box, float(means.mean() * MM), math.nan, 0, cases, means, sizes,
                      method)
    X, y = surface.scaled(L, H), means * MM - surface.offset_mm
    var, dof = pooled_variance(samples)
    signal = _signal_kernel(method, float(np.var(y)))
    if dof == 0:  # one realization a case: the noise is fitted, and said to be
        first = _fit(_regressor(signal + WhiteKernel(1.0, (1e-4, 1e4)), 1e-10, True, seed),
                     X, y)
        var = float(first.kernel_.k2.noise_level) / MM**2
        signal = first.kernel_.k1
    alpha = var * MM**2 / sizes
    surface.gp = _fit(_regressor(signal, alpha, dof > 0, seed), X, y)
    surface.noise_var, surface.noise_dof = var, dof
    logging.info("surface: %s, kernel %s, pooled s = %.2f mm (%d dof)", method,
                 surface.gp.kernel_, math.sqrt(var) * MM, dof)
    return surface


def case_checks(surface, confidence=0.95):
    """Two checks of the surface against each grid case, with the Bonferroni bound for
    all the cases at `confidence`:
    - fit: the case mean minus the surface's mean at the case, over the case mean's own
      standard error. A surface that smooths away a real jump misses the case's own
      interval there; `follows_the_cases` is false and `missed` names the cases.
    - leave one case out: the case predicted by the surface fitted to the others (the
      fitted hyperparameters kept), its residual and z = residual / sqrt(prediction
      variance + the mean's variance): the cross-validated error, and whether the
      surface's own uncertainty covers it (`loo_consistent`, `loo_outside`).
    Returns (rows, summary)."""
    cases = np.array(surface.cases)
    X = surface.scaled(*cases.T)
    y = surface.means * MM - surface.offset_mm
    alpha = surface.noise_var * MM**2 / surface.sizes
    n = len(surface.cases)
    bound = float(stats.norm.ppf(1.0 - 0.5 * (1.0 - confidence) / n))
    fitted = surface.gp.predict(X)
    rows = []
    for i, (L, H) in enumerate(surface.cases):
        keep = np.arange(n) != i
        gp = _fit(_regressor(surface.gp.kernel_, alpha[keep], False, 0), X[keep], y[keep])
        mu, sd = gp.predict(X[i:i + 1], return_std=True)
        sem = math.sqrt(alpha[i])
        fit_z = (y[i] - fitted[i]) / sem if sem > 0 else 0.0
        scale = math.sqrt(sd[0] ** 2 + alpha[i])
        z = (y[i] - mu[0]) / scale if scale > 0 else math.inf
        rows.append({"apron_length": float(L), "barrier_height": float(H),
                     "fit_residual": float((y[i] - fitted[i]) / MM), "fit_z": float(fit_z),
                     "residual": float((y[i] - mu[0]) / MM),
                     "prediction_std": float(sd[0] / MM), "mean_std": float(sem / MM),
                     "z": float(z), "within_spread": bool(abs(z) <= bound),
                     "fit_within_spread": bool(abs(fit_z) <= bound)})
    resid = np.array([r["residual"] for r in rows])
    sem = np.sqrt(surface.noise_var / surface.sizes)
    summary = {"rmse": float(np.sqrt(np.mean(resid**2))),
               "realizations_sem_rms": float(np.sqrt(np.mean(sem**2))),
               "z_bound": bound,
               "follows_the_cases": all(r["fit_within_spread"] for r in rows),
               "missed": [[r["apron_length"], r["barrier_height"]] for r in rows
                          if not r["fit_within_spread"]],
               "loo_consistent": all(r["within_spread"] for r in rows),
               "loo_outside": [[r["apron_length"], r["barrier_height"]] for r in rows
                               if not r["within_spread"]]}
    return rows, summary


def evaluation_grid(surface, points):
    """The fine grid over the cases' box ((nL, nH) points), as two 1-D axes."""
    nL, nH = (max(int(p), 2) for p in points)
    return (np.linspace(*surface.box[0], nL if surface.box[0, 1] > surface.box[0, 0] else 1),
            np.linspace(*surface.box[1], nH if surface.box[1, 1] > surface.box[1, 0] else 1))


def _quantiles(values, confidence):
    """The equal-tailed interval of draws, without interpolation (a ratio draw may be
    infinite: no barrier); None for an infinite end."""
    q = np.quantile(values, [0.5 - 0.5 * confidence, 0.5 + 0.5 * confidence],
                    method="inverted_cdf")
    return [float(v) if np.isfinite(v) else None for v in q]


def _ratio(L, H):
    return np.where(H > 0, L / np.where(H > 0, H, 1.0), np.inf)


def posterior_summary(surface, design_margin, level, cost, confidence=0.95,
                      points=(41, 41), n_draws=2000, seed=0):
    """The optimum and the design region from joint draws of the surface on the fine
    grid and at the cases. Returns (summary dict, fields dict of (nL, nH) arrays:
    mean, std, probability_within_margin, in_region)."""
    Lg, Hg = evaluation_grid(surface, points)
    LL, HH = np.meshgrid(Lg, Hg, indexing="ij")
    cases = np.array(surface.cases)
    Lp = np.concatenate([LL.ravel(), cases[:, 0]])
    Hp = np.concatenate([HH.ravel(), cases[:, 1]])
    f = surface.draws(Lp, Hp, n_draws, seed)
    mean, std = surface.predict(Lp, Hp)
    ng = LL.size
    least = np.argmin(f[:, :ng], axis=1)
    Ld, Hd = LL.ravel()[least], HH.ravel()[least]
    # within the margin of the best of the same draw (the grid's least and the cases')
    best_of_draw = f.min(axis=1, keepdims=True)
    p_within = np.mean(f - best_of_draw <= design_margin, axis=0)
    in_region = p_within >= level
    k_opt = int(np.argmin(mean[:ng]))
    # each draw's least point falls in the cell of the nearest grid case
    Xc = surface.scaled(cases[:, 0], cases[:, 1])
    Xd = surface.scaled(Ld, Hd)
    cell = np.argmin(((Xd[:, None, :] - Xc[None, :, :]) ** 2).sum(axis=2), axis=1)
    p_cell = np.bincount(cell, minlength=len(cases)) / n_draws
    ratios = _ratio(Ld, Hd)
    L_opt, H_opt = float(LL.ravel()[k_opt]), float(HH.ravel()[k_opt])
    region_pts = np.flatnonzero(in_region[:ng])
    scales = surface.length_scales
    out = {
        "method": surface.method, "kernel": surface.kernel_text,
        "length_scales": scales,
        # a length scale at its lower bound: the grid's spacing in that direction is
        # coarser than the surface's correlation, so between grid points it knows little
        "length_scale_at_lower_bound": ([name for name, v in scales.items()
                                         if v <= LENGTH_SCALE_BOUNDS[0] * 1.001]
                                        if scales else []),
        "noise_std": math.sqrt(surface.noise_var), "noise_dof": surface.noise_dof,
        "noise_source": ("pooled realizations" if surface.noise_dof else
                         "fitted (one realization per case: no spread measured)"),
        "draws": n_draws, "points": [len(Lg), len(Hg)], "confidence": confidence,
        "apron_length": L_opt, "barrier_height": H_opt,
        "ratio_L_over_H": L_opt / H_opt if H_opt > 0 else None,
        "value": float(mean[k_opt]), "value_std": float(std[k_opt]),
        "apron_length_ci": _quantiles(Ld, confidence),
        "barrier_height_ci": _quantiles(Hd, confidence),
        "ratio_L_over_H_ci": _quantiles(ratios, confidence),
        "probability_no_barrier": float(np.mean(Hd <= 0.0)),
        "probability_optimum_in_cell": [
            {"apron_length": float(a), "barrier_height": float(b),
             "probability": float(p)} for (a, b), p in zip(cases, p_cell, strict=True)],
        "design_margin": design_margin, "region_level": level,
        "region": region_summary(LL.ravel(), HH.ravel(), region_pts, ng),
        "cases": [{"apron_length": float(a), "barrier_height": float(b),
                   "mean": float(m), "surface_mean": float(mean[ng + i]),
                   "surface_std": float(std[ng + i]),
                   "probability_within_margin": float(p_within[ng + i])}
                  for i, ((a, b), m, p) in enumerate(zip(cases, surface.means,
                                                         p_within[ng:], strict=True))],
    }
    out["recommended"] = surface_recommended(LL.ravel(), HH.ravel(), mean[:ng],
                                             p_within[:ng], k_opt, level, cost, cases,
                                             (Lg, Hg))
    fields = {"L": Lg, "H": Hg, "mean": mean[:ng].reshape(LL.shape),
              "std": std[:ng].reshape(LL.shape),
              "probability_within_margin": p_within[:ng].reshape(LL.shape),
              "optimum_L": Ld, "optimum_H": Hd}
    return out, fields


def region_summary(L, H, idx, ng):
    if idx.size == 0:
        return {"points": 0, "share": 0.0, "apron_length": None, "barrier_height": None,
                "ratio_L_over_H": None}
    r = _ratio(L[idx], H[idx])
    finite = r[np.isfinite(r)]
    return {"points": int(idx.size), "share": float(idx.size / ng),
            "apron_length": [float(L[idx].min()), float(L[idx].max())],
            "barrier_height": [float(H[idx].min()), float(H[idx].max())],
            "ratio_L_over_H": ([float(finite.min()), float(finite.max())] if finite.size
                               else None),
            "includes_no_barrier": bool(np.any(H[idx] <= 0.0))}


def surface_recommended(L, H, mean, p_within, k_opt, level, cost, cases, axes):
    """The cheapest point of the design region by the cost rule (the smaller mean on a
    tie); where the region is empty, the surface's least point. `interpolated`: the
    point is not a case of the grid."""
    idx = np.flatnonzero(p_within >= level)
    if idx.size:
        costs = np.round([structure_cost(a, b, cost) for a, b in zip(L[idx], H[idx],
                                                                      strict=True)], 12)
        k = int(idx[np.lexsort((mean[idx], costs))[0]])
        standing = (f"within the design margin of the best with probability "
                    f"{p_within[k]:.2f} (>= {level:g})")
    else:
        k = k_opt
        standing = (f"the surface's least point: no point is within the design margin of "
                    f"the best with probability {level:g}")
    step = [np.diff(a).min() if a.size > 1 else 1.0 for a in axes]
    on_grid = any(abs(L[k] - a) < 0.5 * step[0] and abs(H[k] - b) < 0.5 * step[1]
                  for a, b in cases)
    c_opt = float(structure_cost(L[k_opt], H[k_opt], cost))
    c = float(structure_cost(L[k], H[k], cost))
    return {"apron_length": float(L[k]), "barrier_height": float(H[k]),
            "ratio_L_over_H": float(L[k] / H[k]) if H[k] > 0 else None,
            "mean": float(mean[k]), "probability_within_margin": float(p_within[k]),
            "standing": standing, "interpolated": not on_grid, "cost": c,
            "optimum_cost": c_opt,
            "saving": (c_opt - c) / c_opt if c_opt > 0 else 0.0}


def study_surface(ds, name="max_scour_depth", instant=None, design_margin=0.002,
                  level=0.9, cost=None, confidence=0.95, method="gp", points=(41, 41),
                  n_draws=2000, seed=0):
    """The surface of a study database: (summary for optimum.json, surface dataset)."""
    samples = case_samples(figure_of_merit(ds, name, instant))
    if len(samples) < 2:  # one case is a point, not a surface: say so, in both files
        text = "no response surface: the study has one case"
        return ({"statement": text, "cases": len(samples)},
                xr.Dataset(attrs={"title": text, "Conventions": "CF-1.8",
                                  "history": _history()}))
    surface = fit_surface(samples, method, seed)
    summary, fields = posterior_summary(surface, design_margin, level, cost, confidence,
                                        points, n_draws, seed)
    rows, checks = case_checks(surface, confidence)
    summary["case_checks"] = checks | {"cases": rows}
    summary["figure_of_merit"] = name
    return summary, surface_dataset(fields, summary, rows, name, ds.attrs)


def _history():
    return (f"{datetime.datetime.now(datetime.UTC).isoformat(timespec='seconds')} "
            "dam_scour response surface of the study database")


def surface_dataset(fields, summary, loo_rows, name, study_attrs=None):
    """The surface on its fine grid as a CF dataset (results/surface.nc)."""
    grid = ("apron_length", "barrier_height")
    coords = {"apron_length": ("apron_length", fields["L"],
                               {"units": "m", "long_name": "apron length"}),
              "barrier_height": ("barrier_height", fields["H"],
                                 {"units": "m", "long_name": "end-barrier height (0: none)"})}
    margin_mm = summary["design_margin"] * MM
    case = ("case",)
    out = xr.Dataset({
        f"{name}_surface_mean": (grid, fields["mean"], {
            "units": "m", "long_name": f"posterior mean of the response surface of {name}"}),
        f"{name}_surface_std": (grid, fields["std"], {
            "units": "m", "long_name": f"posterior standard deviation of the mean surface "
                                       f"of {name}"}),
        "probability_within_margin": (grid, fields["probability_within_margin"], {
            "units": "1", "long_name": f"probability that the design is within "
                                       f"{margin_mm:g} mm of the best design"}),
        "in_design_region": (grid, (fields["probability_within_margin"]
                                    >= summary["region_level"]).astype("int32"), {
            "units": "1", "flag_values": np.array([0, 1], dtype="int32"),
            "flag_meanings": "outside inside",
            "long_name": f"within {margin_mm:g} mm of the best with probability >= "
                         f"{summary['region_level']:g}"}),
        "optimum_apron_length": (("draw",), fields["optimum_L"], {
            "units": "m", "long_name": "apron length of the least point of each posterior "
                                       "draw"}),
        "optimum_barrier_height": (("draw",), fields["optimum_H"], {
            "units": "m", "long_name": "barrier height of the least point of each posterior "
                                       "draw"}),
        "case_apron_length": (case, [r["apron_length"] for r in loo_rows],
                              {"units": "m", "long_name": "apron length of a grid case"}),
        "case_barrier_height": (case, [r["barrier_height"] for r in loo_rows],
                                {"units": "m", "long_name": "barrier height of a grid case"}),
        "loo_residual": (case, [r["residual"] for r in loo_rows], {
            "units": "m", "long_name": "case mean minus the surface fitted without the case"}),
        "loo_z": (case, [r["z"] for r in loo_rows], {
            "units": "1", "long_name": "leave-one-case-out residual over its standard "
                                       "deviation (prediction and case mean)"}),
        "fit_residual": (case, [r["fit_residual"] for r in loo_rows], {
            "units": "m", "long_name": "case mean minus the surface at the case"}),
    }, coords=coords)
    out["draw"] = ("draw", np.arange(fields["optimum_L"].size, dtype="int32"),
                   {"units": "1", "long_name": "posterior draw"})
    out["case"] = ("case", np.arange(len(loo_rows), dtype="int32"),
                   {"units": "1", "long_name": "grid case"})
    attrs = {k: v for k, v in (study_attrs or {}).items()
             if k in ("Conventions", "solver_version", "git_commit", "config_sha256")}
    attrs.update(title="Response surface of the figure of merit over the design space",
                 surface_method=summary["method"], surface_kernel=summary["kernel"],
                 noise_std_m=summary["noise_std"], noise_source=summary["noise_source"],
                 design_margin_m=summary["design_margin"],
                 region_level=summary["region_level"], confidence=summary["confidence"])
    attrs.setdefault("Conventions", "CF-1.8")
    attrs["history"] = _history()
    out.attrs.update(attrs)
    return out


def range_text(pair, scale, unit, open_end="no barrier"):
    if pair is None:
        return "-"
    lo, hi = pair
    if lo is None and hi is None:
        return open_end
    finite = [v for v in (lo, hi) if v is not None]
    d = decimals(0.5 * (max(finite) - min(finite)) * scale, 0) if len(finite) == 2 else 0
    lo_t = f"{lo * scale:.{d}f}" if lo is not None else open_end
    hi_t = f"{hi * scale:.{d}f}" if hi is not None else f"unbounded ({open_end})"
    return f"{lo_t} to {hi_t}{unit}"


def surface_statement(summary) -> str:
    """One sentence: the surface's optimal design and ratio with their intervals, and the
    design region (or that there is none at the stated probability)."""
    pct = f"{summary['confidence'] * 100:g} %"
    ratio = summary["ratio_L_over_H"]
    text = (f"response surface: least at L = {summary['apron_length']:.2f} m "
            f"({pct}: {range_text(summary['apron_length_ci'], 1.0, ' m')}), "
            f"H = {summary['barrier_height'] * MM:.0f} mm "
            f"({range_text(summary['barrier_height_ci'], MM, ' mm')}), L/H = "
            + (f"{ratio:.0f}" if ratio is not None else "none (no barrier)")
            + f" ({range_text(summary['ratio_L_over_H_ci'], 1.0, '')})")
    region = summary["region"]
    margin = f"{summary['design_margin'] * MM:g} mm"
    if region["points"]:
        text += (f"; design region (within {margin} of the best with probability >= "
                 f"{summary['region_level']:g}): L {range_text(region['apron_length'], 1.0, ' m')}"
                 f", H {range_text(region['barrier_height'], MM, ' mm')}, L/H "
                 f"{range_text(region['ratio_L_over_H'], 1.0, '')}")
    else:
        text += (f"; no design is within {margin} of the best with probability "
                 f"{summary['region_level']:g}: the region is empty at this many "
                 "realizations")
    return text


def with_believed_case(surface, L, H, realizations):
    """The surface as if the case (L, H) had been run with `realizations` and had come
    out at the surface's own mean there (the 'kriging believer'): the mean is unchanged,
    the uncertainty around the case shrinks, so that the next pick goes elsewhere."""
    mean, _ = surface.predict([L], [H])
    cases = surface.cases + [(float(L), float(H))]
    means = np.append(surface.means, mean[0])
    sizes = np.append(surface.sizes, realizations)
    new = Surface(None, surface.box, surface.offset_mm, surface.noise_var, surface.noise_dof,
                  cases, means, sizes, surface.method)
    X = new.scaled(*np.array(cases).T)
    alpha = surface.noise_var * MM**2 / sizes
    new.gp = _fit(_regressor(surface.gp.kernel_, alpha, False, 0), X,
                  means * MM - surface.offset_mm)
    return new


def membership_uncertainty(surface, L, H, design_margin, n_draws=1000, seed=0):
    """min(p, 1 - p) at the points, p the probability that a point is within the margin
    of the best (the best over the surface's fine grid and the points): the chance that
    the design region misclassifies the point."""
    Lg, Hg = evaluation_grid(surface, (21, 21))
    LL, HH = np.meshgrid(Lg, Hg, indexing="ij")
    Lp = np.concatenate([LL.ravel(), np.asarray(L, float)])
    Hp = np.concatenate([HH.ravel(), np.asarray(H, float)])
    f = surface.draws(Lp, Hp, n_draws, seed)
    p = np.mean(f - f.min(axis=1, keepdims=True) <= design_margin, axis=0)[LL.size:]
    return np.minimum(p, 1.0 - p), p


def place_cases(surface, candidates, n_cases, realizations, design_margin, n_draws=1000,
                seed=0):
    """Pick n_cases of the candidates [(L, H)] one by one, each the candidate with the
    largest min(p, 1 - p) s^2 / (s^2 + s_r^2 / K): the chance that the design region
    misclassifies it (membership_uncertainty) times the share of its posterior variance
    s^2 that K realizations there (each of variance s_r^2, the pooled spread) would
    remove; then the pick is believed run (with_believed_case) before the next, so the
    picks spread. Returns a row per pick: the case, p, the misclassification, the
    variance share, the posterior mean and standard deviation at the pick."""
    left = [tuple(map(float, c)) for c in candidates]
    picks = []
    for k in range(min(n_cases, len(left))):
        L, H = np.array(left).T
        risk, p = membership_uncertainty(surface, L, H, design_margin, n_draws, seed + k)
        mean, std = surface.predict(L, H)
        share = std**2 / (std**2 + surface.noise_var / realizations)
        i = int(np.argmax(risk * share))
        picks.append({"apron_length": left[i][0], "barrier_height": left[i][1],
                      "probability_within_margin": float(p[i]),
                      "misclassification": float(risk[i]), "variance_share": float(share[i]),
                      "surface_mean": float(mean[i]), "surface_std": float(std[i])})
        surface = with_believed_case(surface, *left[i], realizations)
        del left[i]
    return picks
