"""results/answer.md: the study's answer as a page, written by the pipeline from its own
files (study.nc, optimum.json, claims.csv, catalogue.csv and the runs' attributes), so
that no result is ever typed into a document by hand.
"""

import datetime
import json
import math

import pandas as pd
import xarray as xr
from scipy import stats

from dam_scour.analysis.database import case_table, recommended_statement
from dam_scour.analysis.numbers import interval, value_at, with_interval
from dam_scour.analysis.robustness import NOT_POOLED
from dam_scour.case import case_label

MM = 1000.0  # the page shows lengths in mm


def _mm(v, digits=1):
    return "-" if v is None or not math.isfinite(v) else f"{v * MM:.{digits}f}"


def _grid(table, cell):
    """A Markdown grid of the cases of a case_table (rows L, columns H); cell(row, L, H)
    formats one case's row (None where the case is missing)."""
    Ls = sorted(table.apron_length.unique())
    Hs = sorted(table.barrier_height.unique())
    lines = ["| L (m) \\ H (mm) | " + " | ".join(f"{h * MM:g}" for h in Hs) + " |",
             "|---|" + "---|" * len(Hs)]
    for L in Ls:
        cells = []
        for H in Hs:
            row = table[(table.apron_length == L) & (table.barrier_height == H)]
            cells.append(cell(None if row.empty else row.iloc[0], L, H))
        lines.append(f"| {L:g} | " + " | ".join(cells) + " |")
    return lines


def _mean_pm(r, show):
    """An ensemble mean +- half its confidence interval, each through show()."""
    text = show(r["mean"])
    if r["n"] > 1 and math.isfinite(r["ci_high"]):
        text += f" +- {show(0.5 * (r['ci_high'] - r['ci_low']))}"
    return text


def case_grid(table, best):
    """The figure of merit per case as a Markdown grid (rows L, columns H): ensemble
    mean +- half its confidence interval, mm; the least case in bold."""
    def cell(r, L, H):
        if r is None:
            return ""
        text = _mean_pm(r, _mm)
        if math.isclose(L, best["apron_length"]) and math.isclose(H, best["barrier_height"]):
            text = f"**{text}**"
        return text
    return _grid(table, cell)


def face_grid(ds, confidence=0.95):
    """How often and how long the scour reach holds a face steeper than phi + 10 deg
    (study.nc's steep_face_fraction and steep_face_longest) per case, as a Markdown
    grid: the fraction of the window's outputs and, in brackets, the longest stretch
    (s), ensemble means +- half their confidence interval; [] for a study without the
    diagnostic."""
    if "steep_face_fraction" not in ds or "steep_face_longest" not in ds:
        return []
    share = case_table(ds, "steep_face_fraction", confidence=confidence)
    longest = case_table(ds, "steep_face_longest", confidence=confidence).set_index(
        ["apron_length", "barrier_height"])

    def two_digits(v):
        return f"{v:.2f}" if math.isfinite(v) else "-"

    def cell(r, L, H):
        if r is None:
            return "-"
        if not math.isfinite(r["mean"]):
            return "- (- s)"
        return (f"{_mean_pm(r, two_digits)} "
                f"({_mean_pm(longest.loc[(L, H)], two_digits)} s)")
    return _grid(share, cell)


def claims_table(claims):
    """The claims with each effect and interval to the precision the interval supports."""
    lines = ["| claim | case | effect | interval | verdict |", "|---|---|---|---|---|"]
    for r in claims.itertuples():
        lo, hi = (None, None) if pd.isna(r.ci_low) else (float(r.ci_low), float(r.ci_high))
        value = value_at(float(r.value), lo, hi, default=2)
        span = interval(lo, hi, default=2)
        if getattr(r, "test", "difference") == "equivalence":
            span += " (90 %, two one-sided tests)"
        lines.append(f"| {r.claim} | {r.case} | {value} {r.units} | {span} "
                     f"| {r.verdict} |")
    return lines


def _design(L, H):
    return case_label(L, H) + (f", L/H = {L / H:.0f}" if H > 0 else "")


def surface_section(best):
    """The optimal design and ratio from the response surface, with their intervals, and
    the design region; first on the page (after the closures' section)."""
    s = best.get("surface")
    if s is None or "case_checks" not in s:  # none, or a one-case study's note
        return [] if s is None else ["## The response surface", "", s["statement"] + ".",
                                     ""]
    pct = f"{s['confidence']:.0%}"
    checks = s["case_checks"]
    z = float(stats.norm.ppf(0.5 + 0.5 * s["confidence"]))
    band = (s["value"] - z * s["value_std"], s["value"] + z * s["value_std"])
    model = {"gp": "a Gaussian process", "quadratic": "a quadratic regression"}.get(
        s["method"], s["method"])
    lines = ["## The optimal design from the response surface", "",
             f"**{s['statement']}**", "",
             f"- The surface: {model} over every run (kernel {s['kernel']}, length scales "
             "in units of the grid's span), the noise of a case mean from the "
             f"realizations' spread ({s['noise_source']}, s = {_mm(s['noise_std'])} mm). "
             "How to read it: docs/uncertainty.md."]
    for name in s.get("length_scale_at_lower_bound", []):
        words = name.replace("_", " ")
        lines.append(f"- Its length scale in {words} is at its lower bound: the grid's "
                     f"values of {words} are too far apart for the surface to interpolate "
                     f"between them, so more values of {words}, not more realizations, "
                     "would narrow the optimum there.")
    lines += [f"- Its least point: {_design(s['apron_length'], s['barrier_height'])}, "
             f"{with_interval(s['value'], *band, MM)} mm (mean and {pct} band);"
             f" no barrier is the optimum in {s['probability_no_barrier']:.0%} of the "
             f"posterior draws ({s['draws']}).",
             "- The chance that the optimum lies in each grid case's cell: " + "; ".join(
                 f"{case_label(c['apron_length'], c['barrier_height'])} "
                 f"{c['probability']:.0%}" for c in sorted(
                     s["probability_optimum_in_cell"], key=lambda c: -c["probability"])
                 if c["probability"] >= 0.005) + "."]
    rec = s.get("recommended")
    if rec is not None:
        where = "interpolated, between the grid cases" if rec["interpolated"] else "a grid case"
        design = _design(rec["apron_length"], rec["barrier_height"])
        saving = (f"; {rec['saving'] * 100:.0f} % less structure than the surface's least "
                  "point" if rec["saving"] > 0 else "")
        lines.append(f"- Recommended by the surface: {design} ({where}): "
                     f"{rec['standing']}{saving}.")
    follows = ("passes within its own interval at every case" if checks["follows_the_cases"]
               else "misses the interval of " + "; ".join(case_label(a, b) for a, b in
                                                          checks["missed"])
               + " (a jump it smooths away)")
    loo = ("every left-out case within the surface's own uncertainty"
           if checks["loo_consistent"] else "outside the surface's own uncertainty at "
           + "; ".join(case_label(a, b) for a, b in checks["loo_outside"]))
    lines += [f"- Against the cases ({pct} over all cases, |z| <= {checks['z_bound']:.2f}): "
              f"the surface {follows}. Leaving one case out, it predicts the case with an "
              f"error of {_mm(checks['rmse'])} mm (root mean square) against "
              f"{_mm(checks['realizations_sem_rms'])} mm for a case mean's own standard "
              f"error; {loo}.", ""]
    return lines


def provenance(ds, catalogue, run_attrs):
    """Code, machine and cost of the study, from study.nc and the runs' own attributes."""
    machines = sorted({a.get("machine", "not recorded") for a in run_attrs})
    finish = [datetime.datetime.fromisoformat(a["history"].split()[0]) for a in run_attrs
              if "history" in a]
    starts = [f - datetime.timedelta(seconds=float(a["wall_time_s"]))
              for f, a in zip(finish, run_attrs, strict=False)]
    core_h = float(catalogue.wall_time_s.sum()) / 3600.0
    lines = [f"- Code: dam_scour {ds.attrs.get('solver_version', '?')}, git commit "
             f"`{ds.attrs.get('git_commit', 'unknown')}`.",
             f"- Runs: {len(catalogue)} ({catalogue.status.eq('ok').sum()} completed), "
             f"dp = {float(catalogue.dp.iloc[0]) * MM:.4g} mm, "
             f"{int(catalogue.particles.max())} particles at most, "
             f"{core_h:.2f} h of run time in all (one thread each unless the study says "
             f"otherwise).",
             f"- Machine: {'; '.join(machines)}."]
    if finish:
        span = (max(finish) - min(starts)).total_seconds()
        lines.append(f"- Elapsed from the first run's start to the last run's end: "
                     f"{span / 60:.1f} min (runs finished "
                     f"{min(finish):%Y-%m-%d %H:%M} to "
                     f"{max(finish):%Y-%m-%d %H:%M} UTC).")
    return lines


def robust_section(robust_csv, closure_optimum_json):
    """The answer under every closure (snakemake closures): each claim's robust verdict
    and the optimum over the closures, first on the page."""
    robust = pd.read_csv(robust_csv)
    with open(closure_optimum_json) as f:
        best = json.load(f)
    lines = ["## What holds under every closure of the sediment model", "",
             f"The claims tested under each of {len(best['closures'])} closures "
             f"({', '.join(best['closures'])}; docs/closures.md), from "
             "`robust_claims.csv`. *For a further closure*: the effect pooled over the "
             "closures with the closure as a random effect, and its prediction interval "
             "for one more closure of the same kind (docs/closures.md); the claim holds or "
             "is refuted there only where that interval excludes zero.", "",
             "| claim | case | under every closure | for a further closure | pooled effect "
             "(prediction interval) | holds / refuted / not resolved | effect over the "
             "closures |", "|---|---|---|---|---|---|---|"]
    for r in robust.itertuples():
        pooled = getattr(r, "pooled_verdict", NOT_POOLED)
        effect = ("-" if pooled == NOT_POOLED else
                  with_interval(r.pooled, r.prediction_low, r.prediction_high) + f" {r.units}")
        lines.append(f"| {r.claim} | {r.case} | **{r.robust}** | {pooled} | {effect} | "
                     f"{r.holds} / {r.refuted} / {r.not_resolved} | "
                     f"{interval(r.value_min, r.value_max)} {r.units} |")
    lines += ["", f"Optimum: {best['statement']}.", ""]
    surfaces = best.get("surface")
    if surfaces:
        lines += [f"Response surface under each closure: {surfaces['statement']}.", ""]
        lines += [f"- {name}: {s['statement']}." for name, s in
                  surfaces["per_closure"].items()]
        lines.append("")
    return lines


def answer_page(study, optimum_json, claims_csv, catalogue_csv, name, instant=None,
                robust_csv=None, closure_optimum_json=None):
    """The page's Markdown text; with the closure study's files, it leads with what
    holds under every closure."""
    with open(optimum_json) as f:
        best = json.load(f)
    claims = pd.read_csv(claims_csv)
    catalogue = pd.read_csv(catalogue_csv)
    run_attrs = []
    for path in catalogue.run:
        with xr.open_dataset(path) as run:
            run_attrs.append(dict(run.attrs))
    with xr.open_dataset(study) as ds:
        table = case_table(ds, name, instant)
        k = int(ds.sizes.get("realization", 1))
        confidence = float(best.get("confidence", 0.95))
        prov = provenance(ds, catalogue, run_attrs)
        faces = face_grid(ds, confidence)
    others = [c for c in best.get("indistinguishable", [])
              if not (math.isclose(c["apron_length"], best["apron_length"])
                      and math.isclose(c["barrier_height"], best["barrier_height"]))]
    lines = ["# The answer of this study", "",
             "Written by the pipeline (`snakemake --cores 2`) from `results/study.nc`, "
             "`optimum.json`, `claims.csv` and `catalogue.csv`; rerunning the study "
             "rewrites it. How to read it: README.md, docs/uncertainty.md.", ""]
    if robust_csv is not None:
        lines += robust_section(robust_csv, closure_optimum_json)
    lines += surface_section(best)
    rec = best.get("recommended")
    if rec is not None:
        rule = best["cost_rule"]
        lines += ["## The recommended design of the grid", "",
                  f"**{recommended_statement(best)}**", "",
                  f"- The cheapest of the {rec['candidates']} case(s) that are the least, "
                  "equivalent to it within the design margin "
                  f"(+-{_mm(best['design_margin'])} mm), or within the margin of the best "
                  f"with probability >= {best['design_probability']:g}, by the cost rule "
                  f"{rule['per_m_apron']:g} per m of apron + "
                  f"{rule['per_m_barrier_height']:g} per m of barrier height "
                  f"({rule.get('units', 'cost units')}): {rec['cost']:.4g} against "
                  f"{rec['least_cost']:.4g} for the least-mean case.", ""]
    lines += ["## The optimum", "", f"**{best['statement']}**", ""]
    lo, hi = best.get("value_ci") or [math.nan, math.nan]
    lines += [f"- Least ensemble mean of `{name}`: "
              f"{case_label(best['apron_length'], best['barrier_height'])}, "
              f"{_mm(best['value'])} mm ({confidence:.0%} interval {_mm(lo)} to "
              f"{_mm(hi)} mm), the least in {best.get('probability', math.nan):.0%} of "
              f"the draws of the case means."]
    if others:
        names = "; ".join(f"{case_label(c['apron_length'], c['barrier_height'])} "
                          f"({_mm(c['mean'])} mm, p {c['p_value']:.2f})" for c in others)
        lines.append(f"- Not distinguishable from it at {confidence:.0%}: {names}.")
    same = best.get("equivalent_to_least") or []
    if same:
        names = "; ".join(f"{case_label(c['apron_length'], c['barrier_height'])} "
                          f"({_mm(c['mean'])} mm)" for c in same)
        lines.append(f"- Equivalent to it within +-{_mm(best['design_margin'])} mm (two "
                     f"one-sided tests): {names}.")
    lines += ["", f"## `{name}` per case", "",
              f"Ensemble mean in mm +- half its {confidence:.0%} t-interval, K = {k} "
              "realizations per case; bold: the least mean.", ""]
    lines += case_grid(table, best)
    if faces:
        lines += ["", "## Faces steeper than the friction angle", "",
                  "A cohesionless bed under water cannot hold a face steeper than its "
                  "friction angle phi; the model's does for a while (docs/sediment_model.md, "
                  "Limits). Per case: the fraction of the analysis window's outputs whose "
                  "scour reach has a face steeper than phi + 10 deg over `bed.face_width`, "
                  "and in brackets the longest stretch of them, ensemble means +- half "
                  f"their {confidence:.0%} t-interval.", ""]
        lines += faces
    lines += ["", "## The paper's claims", "",
              "holds / refuted: the 95 % interval excludes zero; not resolved: it does not. "
              "A claim of no effect holds where its 90 % interval lies inside the design "
              "margin (equivalent), is refuted where its 95 % interval excludes zero "
              "(different), and is otherwise not resolved.", ""]
    lines += claims_table(claims)
    lines += ["", "## How this was computed", ""] + prov
    return "\n".join(lines) + "\n"


def write_answer(out, *args, **kwargs):
    text = answer_page(*args, **kwargs)
    with open(out, "w") as f:
        f.write(text)
    return text


