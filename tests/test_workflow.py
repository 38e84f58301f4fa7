"""The Snakemake study pipeline on the tiny `test` profile, end to end, in a temporary
copy of the project; the default profile's schedule; the cluster-generic profile with a
local submit command; re-runs touch only what changed."""

import json
import os
import re
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml
from conftest import ROOT
from helpers import cf_errors, check_cf

import dam_scour
from dam_scour.output import run_parameters

TEST_CONFIG = ["--configfiles", "params/study.yaml", ".test/config/config.yaml"]


def project_copy(tmp: Path) -> Path:
    dest = tmp / "project"
    dest.mkdir()
    shutil.copy(ROOT / "Snakefile", dest)
    for folder in ("workflow", "params", ".test", "profiles"):
        shutil.copytree(ROOT / folder, dest / folder)
    return dest


def snakemake(cwd, *args, timeout=900):
    r = subprocess.run(["snakemake", *args], cwd=cwd, capture_output=True, text=True,
                       timeout=timeout)
    return r


def two_thread_runs(output: str) -> list:
    jobs = re.findall(r"rule simulate:\n((?:\s+.*\n)+)", output)
    return [j for j in jobs if re.search(r"^\s*threads: 2$", j, re.M)]


def scheduled(output: str, rule: str) -> int:
    m = re.search(rf"^{rule}\s+(\d+)\s*$", output, re.M)
    return int(m.group(1)) if m else 0


@pytest.fixture(scope="module", autouse=True)
def shared_kernel_cache(tmp_path_factory):
    """One compiled-kernel cache for every project copy of this module: the jobs take
    NUMBA_CACHE_DIR from the environment before the config's numba_cache_dir, so only the
    first copy compiles (about half a minute a copy otherwise). Each copy runs the same
    installed solver, so the cached kernels are the ones it would compile."""
    before = os.environ.get("NUMBA_CACHE_DIR")
    if before is not None:  # the session's (tests/conftest.py): already warm
        yield
        return
    os.environ["NUMBA_CACHE_DIR"] = str(tmp_path_factory.mktemp("numba_cache"))
    yield
    del os.environ["NUMBA_CACHE_DIR"]


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    project = project_copy(tmp_path_factory.mktemp("wf"))
    r = snakemake(project, "--workflow-profile", "workflow/profiles/test")
    assert r.returncode == 0, r.stderr[-3000:]
    return project


def test_study_dataset_has_dimensions_and_provenance(finished):
    ds = xr.open_dataset(finished / "results" / "study.nc")
    for dim, n in (("apron_length", 2), ("barrier_height", 2), ("realization", 2)):
        assert ds.sizes[dim] == n
    assert {"time", "x", "instant"} <= set(ds.dims)
    assert ds.bed_elevation.dims == ("apron_length", "barrier_height", "realization", "time",
                                     "x")
    assert ds.max_scour_depth.dims == ("apron_length", "barrier_height", "realization")
    for suffix in ("mean", "std", "ci_low", "ci_high"):
        assert ds[f"max_scour_depth_{suffix}"].dims == ("apron_length", "barrier_height")
    assert ds.max_scour_depth_at_instant_mean.dims == ("apron_length", "barrier_height",
                                                       "instant")
    # the ensemble statistics are those of the realizations (a check that can fail)
    np.testing.assert_allclose(ds.max_scour_depth_mean, ds.max_scour_depth.mean("realization"))
    assert np.all(ds.max_scour_depth_ci_low <= ds.max_scour_depth_mean)
    # every run has its own seed, recorded
    seeds = ds.seed.values.ravel()
    assert len(set(seeds)) == seeds.size and np.all(seeds >= 0)
    for key in ("solver_version", "git_commit", "config_sha256", "history", "Conventions"):
        assert key in ds.attrs
    # the sediment model is part of the provenance (study_case holds unyielded bed rigid)
    params = run_parameters(ds)
    assert params["sediment.unyielded"] == "rigid"
    assert params["sediment.material"] == "pvc"
    for name, var in ds.variables.items():
        assert "units" in var.attrs, name
    assert list(ds.barrier_height.values) == [0.0, 0.05]


def test_ensemble_statistics_carry_the_units_of_their_variable(finished):
    """A statistic of a depth is a depth: <name>_mean/_std/_ci_* have the units of <name>
    (m, s, m2), a long name that says which statistic, and CF cell_methods over the
    ensemble coordinate (standard_name realization); study.nc and run.nc are written
    with the user's umask, not mkstemp's 0600."""
    ds = xr.open_dataset(finished / "results" / "study.nc")
    stats = [v for v in ds.data_vars if v.endswith(("_mean", "_std", "_ci_low", "_ci_high"))]
    assert len(stats) >= 12
    units = set()
    for name in stats:
        base = name.rsplit("_", 2)[0] if name.endswith(("_ci_low", "_ci_high")) \
            else name.rsplit("_", 1)[0]
        assert ds[name].attrs["units"] == ds[base].attrs["units"], name
        assert ds[base].attrs["long_name"] in ds[name].attrs["long_name"], name
        assert ds[name].attrs["cell_methods"].startswith("ensemble: "), name
        units.add(ds[name].attrs["units"])
    assert {"m", "s", "m2"} <= units
    assert ds.ensemble.attrs["standard_name"] == "realization"
    assert ds.realization.attrs["standard_name"] == "realization"
    mask = os.umask(0)
    os.umask(mask)
    for path in (finished / "results" / "study.nc",
                 finished / "results" / "runs" / "L250_H0" / "r0" / "run.nc"):
        assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~mask, path


def test_study_dataset_is_cf_clean(finished):
    check_cf(finished / "results" / "study.nc")


def test_figures_exist_and_are_not_empty(finished):
    """Fig 5/6 (one per L), 7, 8, 9, S(t), the map and the close-up, PNG and PDF."""
    figures = finished / "results" / "figures"
    for kind in ("png", "pdf"):
        files = sorted(figures.glob(f"*.{kind}"))
        assert len(files) == 8, files
        assert all(f.stat().st_size > 10_000 for f in files)


def test_optimum_is_the_least_ensemble_mean(finished):
    best = json.loads((finished / "results" / "optimum.json").read_text())
    ds = xr.open_dataset(finished / "results" / "study.nc")
    table = ds.max_scour_depth.mean("realization")
    assert best["max_scour_depth"] == pytest.approx(float(table.min()))
    assert float(table.sel(apron_length=best["apron_length"],
                           barrier_height=best["barrier_height"])) == pytest.approx(
                               best["max_scour_depth"])
    assert best["realizations"] == 2 and best["figure_of_merit"] == "max_scour_depth"
    prob = [c["probability"] for c in best["probability_least"]]
    assert len(prob) == 4 and sum(prob) == pytest.approx(1.0)
    same = {(c["apron_length"], c["barrier_height"]) for c in best["indistinguishable"]}
    assert (best["apron_length"], best["barrier_height"]) in same
    assert best["resolved"] == (len(same) == 1 and best["probability"] >= best["confidence"])
    # equivalence within the design margin: each listed case's 90 % interval of its
    # difference from the least lies inside +-design_margin, and the least is not listed
    assert best["design_margin"] == 0.002
    for case in best["equivalent_to_least"]:
        lo, hi = case["equivalence_interval"]
        assert -0.002 < lo <= case["difference"] <= hi < 0.002
        assert (case["apron_length"], case["barrier_height"]) != (best["apron_length"],
                                                                  best["barrier_height"])
    if best["barrier_height"] > 0:
        assert best["ratio_L_over_H"] == pytest.approx(best["apron_length"]
                                                       / best["barrier_height"])
    else:
        assert best["ratio_L_over_H"] is None
    # the recommended design: the cheapest, by the cost rule worked by hand here, of the
    # least, the cases equivalent to it and those within the design margin of the best
    # with probability design_probability or more
    rule = best["cost_rule"]
    assert rule == {"per_m_apron": 0.1, "per_m_barrier_height": 0.1, "units": "m2"}
    good = {(best["apron_length"], best["barrier_height"])} | {
        (c["apron_length"], c["barrier_height"]) for c in best["equivalent_to_least"]} | {
        (c["apron_length"], c["barrier_height"]) for c in best["probability_within_margin"]
        if c["probability"] >= best["design_probability"]}
    rec = best["recommended"]
    assert (rec["apron_length"], rec["barrier_height"]) in good
    assert rec["cost"] == pytest.approx(min(0.1 * a + 0.1 * b for a, b in good))
    assert rec["candidates"] == len(good) and "recommended:" in best["statement"]


def test_the_surface_is_fitted_to_the_study(finished):
    """optimum.json's surface: the least point and L/H inside the grid's box with their
    intervals around them, a probability per grid cell summing to one, the case checks
    of every case; results/surface.nc on its fine grid, CF-clean, whose least mean is
    optimum.json's point and whose draws give its interval."""
    best = json.loads((finished / "results" / "optimum.json").read_text())
    s = best["surface"]
    assert 0.25 <= s["apron_length"] <= 0.5 and 0.0 <= s["barrier_height"] <= 0.05
    lo, hi = s["apron_length_ci"]
    assert 0.25 <= lo <= s["apron_length"] <= hi <= 0.5
    assert sum(c["probability"] for c in s["probability_optimum_in_cell"]) == \
        pytest.approx(1.0)
    assert len(s["case_checks"]["cases"]) == 4 and s["noise_dof"] == 4  # 4 cases x (2 - 1)
    assert "response surface" in s["statement"] and s["recommended"]["cost"] >= 0
    path = finished / "results" / "surface.nc"
    assert not cf_errors(path)
    with xr.open_dataset(path) as surface:
        mean = surface.max_scour_depth_surface_mean
        k = np.unravel_index(int(np.argmin(mean.values)), mean.shape)
        assert float(surface.apron_length[k[0]]) == pytest.approx(s["apron_length"])
        assert float(surface.barrier_height[k[1]]) == pytest.approx(s["barrier_height"])
        draws = surface.optimum_apron_length.values
        assert np.quantile(draws, 0.025, method="inverted_cdf") == pytest.approx(lo)
        assert surface.sizes["draw"] == best["surface"]["draws"]
    page = (finished / "results" / "answer.md").read_text()
    assert page.index("## The optimal design from the response surface") < \
        page.index("## The optimum")
    assert s["statement"] in page


def test_catalogue_has_one_row_per_run(finished):
    cat = pd.read_csv(finished / "results" / "catalogue.csv")
    assert len(cat) == 8 and set(cat["status"]) == {"ok"}
    for col in ("apron_length", "barrier_height", "realization", "seed", "dp", "particles",
                "steps", "wall_time_s", "max_scour_depth", "solver_version"):
        assert col in cat
    assert sorted(cat.realization.unique()) == [0, 1]


def test_claims_table_is_computed(finished):
    """results/claims.csv: a verdict per claim from the allowed three; the test grid
    (H = 0, 50 mm) has the low-barrier claim at both L and the L-against-H claim."""
    claims = pd.read_csv(finished / "results" / "claims.csv")
    assert set(claims.verdict) <= {"holds", "refuted", "not resolved"}
    low = claims[claims.claim.str.startswith("a low barrier")]
    assert len(low) == 2 and np.all(np.isfinite(low.value))
    assert (claims.claim.str.startswith("the apron length matters less")).sum() == 1
    # the claim of no effect, tested for equivalence at each barrier state of the grid
    little = claims[claims.claim.str.startswith("the apron length matters little")]
    assert len(little) == 2 and set(little.test) == {"equivalence"}
    assert set(claims.test) == {"difference", "equivalence"}



def test_answer_page_is_written_from_the_results(finished):
    """results/answer.md carries what the study's own files say, not typed numbers: the
    optimum's statement, every case's mean in mm (to the page's 0.1 mm) and its share of
    outputs with a face steeper than phi + 10 deg (to 0.01), every claim's verdict, and
    the code version and machine the runs recorded."""
    page = (finished / "results" / "answer.md").read_text()
    best = json.loads((finished / "results" / "optimum.json").read_text())
    assert best["statement"] in page
    ds = xr.open_dataset(finished / "results" / "study.nc")
    cases, faces = page.split("## Faces steeper than the friction angle")
    faces = faces.split("## The paper's claims")[0]
    for part, name, scale, digits in ((cases, "max_scour_depth", 1000, 1),
                                      (faces, "steep_face_fraction", 1, 2)):
        grid = [line for line in part.splitlines() if line.startswith("| 0.")]
        assert len(grid) == ds.sizes["apron_length"], name
        means = ds[name].mean("realization") * scale
        for line, L in zip(grid, ds.apron_length.values, strict=True):
            cells = [c.strip().strip("*").split(" +- ")[0].split(" (")[0]
                     for c in line.strip("|").split("|")[1:]]
            want = [f"{float(means.sel(apron_length=L, barrier_height=H)):.{digits}f}"
                    for H in ds.barrier_height.values]
            want = ["-" if w == "nan" else w for w in want]
            assert cells == want, (name, line, want)
    claims = pd.read_csv(finished / "results" / "claims.csv")
    rows = [line for line in page.splitlines() if line.startswith(("| a", "| the "))]
    assert [r.rsplit("|", 2)[-2].strip() for r in rows] == list(claims.verdict)
    run = xr.open_dataset(finished / "results" / "runs" / "L250_H0" / "r0" / "run.nc")
    assert run.attrs["machine"] in page and run.attrs["git_commit"] in page
    assert f"dam_scour {run.attrs['solver_version']}" in page

def test_gather_refuses_a_run_of_another_case(finished, tmp_path):
    """A case's run.nc replaced by another case's: gather stops naming the file and the
    parameter, and the study database is not rewritten."""
    from dam_scour.analysis.study import gather
    from dam_scour.errors import InputError

    runs = finished / "results" / "runs"
    other = runs / "L500_H50" / "r0" / "run.nc"
    resolved = yaml.safe_load((runs / "L250_H0" / "r0" / "scene.resolved.yaml").read_text())
    with xr.open_dataset(runs / "L250_H0" / "r0" / "run.nc") as own:
        expected = own.attrs["config_sha256"]
    assert resolved["parameters"]["apron"]["length"] == 0.25
    with pytest.raises(InputError, match="not the run the study expects"):
        gather([(0, other, expected)], (0.0, 0.3))
    with pytest.raises(InputError, match="before the analysis window"):
        gather([(0, other, None)], (0.0, 2.0))
    # the run it claims to be passes, with its case read from the run itself
    ds = gather([(0, runs / "L250_H0" / "r0" / "run.nc", expected)], (0.0, 0.3))
    assert list(ds.apron_length.values) == [0.25] and list(ds.barrier_height.values) == [0]


TINY_LADDER = """
convergence:
  cases: [[500, 0]]
  realizations: 2
  dp_um: [25000, 20000, 12500]
  profile_time: 0.3
  formal_order: 2.0
  scour_reach: 1.0
  knobs: {case: [500, 0], dp_um: 25000, cfl: [0.2, 0.3], coefsound: [20], coefh: [1.0],
          base: {cfl: 0.3, coefsound: 20}}
"""


def test_convergence_target_on_a_tiny_ladder(finished):
    """`snakemake convergence` end to end on a three-level ladder of 0.3 s runs, two
    realizations a level: one table row per run and per level with its cost and spread,
    the order/GCI row, the (dp, k) budget table, the knob table, and the figures."""
    (finished / "params" / "conv_test.yaml").write_text(TINY_LADDER)
    r = snakemake(finished, "convergence", "--cores", "2", *TEST_CONFIG,
                  "params/conv_test.yaml")
    assert r.returncode == 0, r.stderr[-3000:]
    res = finished / "results"
    with xr.open_dataset(res / "convergence.nc") as ds:
        assert list(ds.dp.values) == [0.0125, 0.02, 0.025]
        assert np.all(ds.wall_time_s.values > 0) and np.all(ds.steps.values > 0)
        assert np.all(ds.realizations.values == 2)
        for name in ("bed_l2_from_finest", "bed_l2_scour_zone"):
            assert np.all(np.isfinite(ds[name].values))
    runs = pd.read_csv(res / "convergence.csv")
    assert len(runs) == 6 and sorted(set(runs.realization)) == [0, 1]
    budget = pd.read_csv(res / "convergence_budget.csv")
    assert len(budget) == 3 * 2  # three levels, k = 1, 2
    k2 = budget[budget.k == 2].set_index("dp").cost_core_s
    k1 = budget[budget.k == 1].set_index("dp").cost_core_s
    np.testing.assert_allclose(k2, 2 * k1)  # k runs cost k times one
    gci = pd.read_csv(res / "convergence_gci.csv")
    assert list(gci.case) == ["L500_H0"] and gci.finest_dp[0] == 0.0125
    # the row is the ladder's: its three values are the levels' ensemble means, and its
    # kind follows their differences (the order and GCI arithmetic is tested on
    # manufactured sequences in test_convergence)
    levels = pd.read_csv(res / "convergence_levels.csv").sort_values("dp")
    f = levels.max_scour_depth.to_numpy()
    np.testing.assert_allclose(gci.loc[0, ["f1", "f2", "f3"]].to_numpy(float), f, rtol=1e-12)
    e21, e32 = f[1] - f[0], f[2] - f[1]
    if e21 == 0.0:
        expected = {"converged"}
    elif e32 == 0.0 or e21 * e32 < 0.0:
        expected = {"oscillatory", "divergent"} if e32 != 0.0 else {"divergent"}
    else:
        expected = {"monotone", "divergent"}  # divergent: no positive order solves it
    assert gci.kind[0] in expected
    assert np.isfinite(gci.uncertainty[0]) == (gci.kind[0] != "divergent")
    # the verdict is the means' kind only where the realizations resolve both steps
    assert gci.finest_step[0] == pytest.approx(f[1] - f[0], rel=1e-12)
    fine, coarse = gci.finest_step_resolved[0], gci.coarse_step_resolved[0]
    assert gci.verdict[0] == {(True, True): gci.kind[0],
                              (False, True): "converged within spread",
                              (True, False): "not converged",
                              (False, False): "not resolved"}[(fine, coarse)]
    # three levels: a range that agrees within its spread can only start at the middle
    assert (gci.converged_from_dp[0] == levels.dp.iloc[1]
            if gci.verdict[0] == "converged within spread"
            else np.isnan(gci.converged_from_dp[0]))
    # the barrier's effect ladder needs a barrier case beside the one without: none here
    effect = pd.read_csv(res / "convergence_effect.csv")
    assert effect.empty and {"verdict", "same_sign_every_level"} <= set(effect.columns)
    # the GCI's sampling interval from the levels' spread (K = 2 a level here)
    assert 0.0 <= gci.monotone_fraction[0] <= 1.0
    assert gci.uncertainty_ci_low[0] <= gci.uncertainty_ci_high[0]
    knobs = pd.read_csv(res / "knobs.csv")
    assert len(knobs) == 2 * 2 and sorted(set(knobs.realization)) == [0, 1]
    assert knobs.seed.nunique() == 4  # every run its own sample
    summary = pd.read_csv(res / "knobs_summary.csv").set_index(["knob", "value"])
    assert summary.loc[("cfl", 0.2), "verdict"] == "reference"  # the smallest CFL
    assert summary.loc[("cfl", 0.3), "verdict"] in ("resolved", "not resolved")
    assert summary.loc[("coefsound", 20), "cfl"] == 0.3  # varied around the base
    # the smoothing length's single value is the base runs, its own reference
    assert summary.loc[("coefh", 1.0), "verdict"] == "reference"
    assert summary.loc[("coefh", 1.0), "cfl"] == 0.3 and set(knobs.coefh) == {1.0}
    assert np.all(summary.runs == 2)
    assert np.all(np.isfinite(summary.density_error_water_p999))
    for name in ("convergence_cost_vs_error", "fig8_scour_vs_barrier_height_gci",
                 "fig9_scour_vs_apron_length_gci"):
        assert (res / "figures" / f"{name}.png").stat().st_size > 10_000


def test_refine_adds_cases_between_the_best(finished):
    """`snakemake refine` in mode midpoints on the test study (L = 250, 500 mm; H = 0,
    50 mm at dp = 25 mm): the apron length half way, 375 mm, is added at both heights
    (25 mm would be one particle), run with the same K = 2, and gathered with the grid's
    cases as ordinary rows of a study database with its own optimum."""
    (finished / "midpoints.yaml").write_text(
        "refine: {mode: midpoints, cases: 1, max_height_mm: 50}\n")
    r = snakemake(finished, "refine", "--cores", "2", *TEST_CONFIG, "midpoints.yaml")
    assert r.returncode == 0, r.stderr[-3000:]
    res = finished / "results" / "refine"
    added = pd.read_csv(res / "cases.tsv", sep="\t")
    assert sorted(map(tuple, added.values.tolist())) == [(375.0, 0.0), (375.0, 50.0)]
    ds = xr.open_dataset(res / "study.nc")
    assert list(ds.apron_length.values) == [0.25, 0.375, 0.5]
    assert ds.sizes["realization"] == 2
    assert np.all(np.isfinite(ds.max_scour_depth.values))  # 3 x 2 cases, all run
    base = xr.open_dataset(finished / "results" / "study.nc")
    np.testing.assert_array_equal(base.max_scour_depth.values,
                                  ds.max_scour_depth.sel(apron_length=[0.25, 0.5]).values)
    best = json.loads((res / "optimum.json").read_text())
    assert len(best["probability_least"]) == 6


def test_refine_places_cases_by_the_surface(finished):
    """`snakemake refine` in the test profile's mode surface with a budget of one case:
    one lattice candidate off the grid, the one the base study's surface said was the
    most uncertain member of the design region (placement.json, with its probability),
    run with K = 2 and refitted: the refined surface has one case more."""
    r = snakemake(finished, "refine", "--cores", "2", *TEST_CONFIG)
    assert r.returncode == 0, r.stderr[-3000:]
    res = finished / "results" / "refine"
    placement = json.loads((res / "placement.json").read_text())
    assert placement["mode"] == "surface" and len(placement["picks"]) == 1
    pick = placement["picks"][0]
    L_mm, H_mm = round(pick["apron_length"] * 1000), round(pick["barrier_height"] * 1000)
    assert 250 < L_mm < 500 and L_mm % 25 == 0 and H_mm in (0, 50)
    assert 0.0 < pick["misclassification"] <= 0.5
    added = pd.read_csv(res / "cases.tsv", sep="\t")
    assert added.values.tolist() == [[L_mm, H_mm]]
    best = json.loads((res / "optimum.json").read_text())
    assert len(best["surface"]["case_checks"]["cases"]) == 5
    with xr.open_dataset(res / "study.nc") as ds:
        assert np.isfinite(ds.max_scour_depth.sel(apron_length=L_mm / 1000,
                                                  barrier_height=H_mm / 1000)).all()


def test_nothing_to_redo_then_only_the_new_case(finished):
    r = snakemake(finished, "-n", *TEST_CONFIG)
    assert r.returncode == 0 and scheduled(r.stdout, "simulate") == 0, r.stdout[-2000:]
    grid = finished / ".test" / "config" / "grid.tsv"
    grid.write_text(grid.read_text() + "750\t50\n")
    r = snakemake(finished, "-n", *TEST_CONFIG)
    assert scheduled(r.stdout, "simulate") == 2, r.stdout[-2000:]  # K = 2 realizations


def test_default_profile_schedules_fifteen_cases_times_k(tmp_path):
    project = project_copy(tmp_path)
    r = snakemake(project, "-n")
    assert r.returncode == 0, r.stderr[-2000:]
    assert scheduled(r.stdout, "simulate") == 15 * 3
    # 45 one-thread runs on 2 cores: 22 pairs, and the last run of the list alone on
    # both cores instead of on one (fill_last_round)
    r = snakemake(project, "-n", "--cores", "2")  # a dry run takes no cores from the profile
    # the study's cost stated before it starts: 45 runs of the reference run (dam_scour/
    # cost.py) at its 41 s each, 0.51 core-hours
    assert "estimated cost: 45 runs at dp = 8.33 mm to 2 s, about 0.51 core-hours" in \
        r.stdout + r.stderr
    jobs = re.findall(r"rule simulate:\n((?:\s+.*\n)+)", r.stdout)
    two = [j for j in jobs if re.search(r"^\s*threads: 2$", j, re.M)]
    assert len(jobs) == 45 and len(two) == 1
    assert "case=L750_H100, realization=2" in two[0]
    # K = 4: 60 runs fill every round, none takes both cores
    r = snakemake(project, "-n", "--cores", "2", "--config", "realizations=4")
    assert scheduled(r.stdout, "simulate") == 60 and not two_thread_runs(r.stdout)
    # (--config would pass "false" as text: the overlay file gives the boolean)
    (project / "params" / "no_fill.yaml").write_text("fill_last_round: false\n")
    r = snakemake(project, "-n", "--cores", "2", "--configfiles", "params/study.yaml",
                  "params/no_fill.yaml")
    assert r.returncode == 0 and scheduled(r.stdout, "simulate") == 45, r.stdout[-2000:]
    assert not two_thread_runs(r.stdout)
    # the check of every run goes first and alone (both cores)
    check = re.findall(r"rule check_runs:\n((?:\s+.*\n)+)", r.stdout)
    assert len(check) == 1 and re.search(r"^\s*threads: 2$", check[0], re.M)


def test_the_default_profile_is_used_without_asking(tmp_path):
    """`snakemake --cores 2` picks up profiles/default (a link to workflow/profiles): the
    resume settings of the README's command come from it."""
    project = project_copy(tmp_path)
    r = snakemake(project, "-n")
    assert r.returncode == 0 and "profile profiles/default" in r.stdout + r.stderr


def test_lint_is_clean():
    r = snakemake(ROOT, "--lint")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]


# a value a shell would run: in a --configfile it must reach the jobs as data
HOSTILE = "cache_$(touch PWNED)_`touch PWNED2`_'q'"


def _cluster_project(tmp_path):
    project = project_copy(tmp_path)
    grid = project / ".test" / "config" / "grid.tsv"
    grid.write_text("apron_length_mm\tbarrier_height_mm\n250\t0\n500\t50\n")
    return project


def test_cluster_generic_profile_refuses_a_shell_value_and_plans_the_runs(tmp_path):
    """The fast half of the cluster test below: a config value holding $(...), backticks
    and quotes is refused on the command line before anything is submitted; from a
    config file the same value is data, and the dry run plans the two cases x K = 2."""
    project = _cluster_project(tmp_path)
    r = snakemake(project, "results/study.nc", "--workflow-profile",
                  "workflow/profiles/cluster-generic", *TEST_CONFIG,
                  "--config", f"numba_cache_dir={HOSTILE}")
    assert r.returncode != 0 and "--config numba_cache_dir: a value with" in r.stderr
    assert not (project / "results" / "runs").exists()
    hostile = project / "hostile.yaml"
    hostile.write_text(yaml.safe_dump({"numba_cache_dir": HOSTILE}))
    r = snakemake(project, "-n", "results/study.nc", "--workflow-profile",
                  "workflow/profiles/cluster-generic", "--configfiles", "params/study.yaml",
                  ".test/config/config.yaml", str(hostile))
    assert r.returncode == 0, r.stderr[-3000:]
    assert scheduled(r.stdout, "simulate") == 4
    assert not list(project.rglob("PWNED*"))


@pytest.mark.slow
def test_cluster_generic_profile_submits_and_completes(tmp_path):
    """The cluster profile, with its local submit command, runs two cases for real. A
    config value holding $(...), backticks and quotes reaches its jobs as data through
    a config file (they use it as a folder name; no command of it runs)."""
    project = _cluster_project(tmp_path)
    hostile = project / "hostile.yaml"
    hostile.write_text(yaml.safe_dump({"numba_cache_dir": HOSTILE}))
    r = snakemake(project, "results/study.nc", "--workflow-profile",
                  "workflow/profiles/cluster-generic", "--configfiles", "params/study.yaml",
                  ".test/config/config.yaml", str(hostile))
    assert r.returncode == 0, r.stderr[-3000:]
    log = (project / "results" / "logs" / "simulate" / "L250_H0_r0.log").read_text()
    assert f"(numba_cache_dir: {HOSTILE})" in log  # the job got the literal value
    assert not list(project.rglob("PWNED*"))
    ds = xr.open_dataset(project / "results" / "study.nc")
    for L, H in ((0.25, 0.0), (0.5, 0.05)):  # the two cases run; the others are NaN
        assert np.all(np.isfinite(ds.max_scour_depth.sel(apron_length=L, barrier_height=H)))
    assert int(np.isnan(ds.max_scour_depth.values).sum()) == 2 * 2  # 2 cases x K = 2


BAD_GRIDS = [
    ("apron_length_mm\tbarrier_height_mm\n250\tlow\n", "row 2: barrier_height_mm"),
    ("apron_length_mm\tbarrier_height_mm\n250\t0\n500.5\t25\n", "row 3: apron_length_mm"),
    ("apron_length_mm\tbarrier_height_mm\n250\n", "row 2: barrier_height_mm"),
    ("apron_length_mm,barrier_height_mm\n250,0\n", "the columns must be"),
    ("apron_length_mm\tbarrier_height_mm\n", "no cases"),
    ("apron_length_mm\tbarrier_height_mm\n250\t" + "9" * 30 + "\n", "longer than 6 digits"),
    ("apron_length_mm\tbarrier_height_mm\n999999999\t25\n", "longer than 6 digits"),
    (bytes(range(256)) * 8, "cannot be read as tab-separated text"),
]


@pytest.mark.parametrize("grid, message", BAD_GRIDS, ids=range(len(BAD_GRIDS)))
def test_a_bad_grid_fails_the_dry_run_naming_the_row(tmp_path, grid, message):
    project = project_copy(tmp_path)
    path = project / ".test" / "config" / "grid.tsv"
    path.write_bytes(grid) if isinstance(grid, bytes) else path.write_text(grid)
    r = snakemake(project, "-n", *TEST_CONFIG)
    out = r.stdout + r.stderr
    assert r.returncode != 0 and message in out, out[-2000:]
    assert "pandas/" not in out  # the workflow's message, not a raw pandas traceback


def test_a_study_larger_than_max_runs_asks_for_allow_large(tmp_path):
    """realizations = 1000 on the grid is 15 000 runs: refused in the dry run with the
    way out named. With allow_large the study is scheduled: shown on the grid's 45 runs
    against a max_runs of 20 (a dry run of 15 000 jobs takes a minute to plan)."""
    r = snakemake(ROOT, "-n", "--config", "realizations=1000")
    said = r.stdout + r.stderr  # Snakemake prints a parse error on either
    assert r.returncode != 0 and "pass --config allow_large=True" in said
    assert "15000 runs" in said
    project = project_copy(tmp_path)  # no runs of its own: every run is scheduled
    r = snakemake(project, "-n", "--config", "max_runs=20")
    assert r.returncode != 0 and "45 runs" in r.stdout + r.stderr
    r = snakemake(project, "-n", "--config", "max_runs=20", "allow_large=True")
    assert r.returncode == 0, r.stderr[-2000:]
    assert scheduled(r.stdout, "simulate") == 45


@pytest.mark.parametrize("setting, key", [
    ("analysis_window: [0.3, 0.1]", "analysis_window"),
    ("profile_time: 99", "profile_time"),
    ("output_interval: 1.0", "output_interval"),
])
def test_inconsistent_times_fail_the_dry_run(tmp_path, setting, key):
    project = project_copy(tmp_path)
    (project / "params" / "bad.yaml").write_text(setting + "\n")
    r = snakemake(project, "-n", *TEST_CONFIG, "params/bad.yaml")
    out = r.stdout + r.stderr
    assert r.returncode != 0 and f"{key}:" in out, out[-2000:]


@pytest.mark.parametrize("grid_row, extra, message", [
    ("5000\t25", [], "apron.length"),
    ("500\t10", [], "solids.barrier.z"),  # under two particles at dp = 25 mm
    ("500\t0", ["--config", "extra_set=[apron.lenght=1]"], "did you mean 'apron.length'"),
])
def test_cases_the_solver_refuses_fail_in_seconds_before_any_run(tmp_path, grid_row, extra,
                                                                 message):
    project = project_copy(tmp_path)
    (project / ".test" / "config" / "grid.tsv").write_text(
        f"apron_length_mm\tbarrier_height_mm\n{grid_row}\n")
    r = snakemake(project, "--cores", "2", *TEST_CONFIG, *extra)
    assert r.returncode != 0
    log = (project / "results" / "logs" / "check_runs.log").read_text()
    assert message in log and "case L" in log, log
    assert not (project / "results" / "runs" / "manifest.tsv").exists()
    # no run started: the check ran first and alone
    assert not (project / "results" / "logs" / "simulate").exists()


def test_kill_9_then_the_same_command_finishes(tmp_path):
    """The workflow killed with SIGKILL mid-run: its running solver job stops by itself
    (no orphan writing into results/), and the same command finishes the study with
    nothing to unlock or rerun by hand."""
    import signal
    import time

    project = project_copy(tmp_path)
    (project / ".test" / "config" / "grid.tsv").write_text(
        "apron_length_mm\tbarrier_height_mm\n250\t0\n")
    # the README's command (the default profile, found through profiles/), on the test study
    command = ["snakemake", "--cores", "2", *TEST_CONFIG,
               # runs of ~15 s after their compilation: killed mid-run
               "--config", "realizations=2", "dp=0.0125", "t_end=0.6"]
    proc = subprocess.Popen(command, cwd=project, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    logs = project / "results" / "logs" / "simulate"
    deadline = time.time() + 300
    while not (logs.exists() and list(logs.glob("*.log"))):  # a run has started
        assert proc.poll() is None and time.time() < deadline, "no run started"
        time.sleep(0.5)
    time.sleep(2.0)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    # the jobs' guard processes look twice a second and stop them within their 30 s
    # grace; a guard (its argv names the job's log) ends with its job
    t_kill = time.time()
    while any(subprocess.run(["pgrep", "-f", str(project / part)],
                             capture_output=True).returncode == 0
              for part in (".snakemake/scripts", "results/logs")):
        assert time.time() < t_kill + 40, "orphaned solver jobs"
        time.sleep(0.5)
    print(f"jobs stopped {time.time() - t_kill:.1f} s after the kill")
    assert not list((project / "results" / "runs").glob("*/r*/run.nc"))
    r = subprocess.run(command, cwd=project, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    with xr.open_dataset(project / "results" / "study.nc") as ds:
        assert ds.sizes["realization"] == 2
        assert np.all(np.isfinite(ds.max_scour_depth.values))


def test_rule_environment_installs_the_workflows_own_source(tmp_path):
    """--sdm conda: the environment file asks for no unpublished version; its
    post-deploy script, run as Snakemake runs it (inside the new environment, with the
    variables the workflow sets while parsing), installs the solver of this source
    tree, which the environment then imports."""
    env = yaml.safe_load((ROOT / "workflow" / "envs" / "sph.yaml").read_text())
    assert not [d for d in env["dependencies"] if isinstance(d, dict)]  # no pip pins
    assert "numba>=0.60" in env["dependencies"]
    r = snakemake(ROOT, "-n", "--print-compilation")  # the parse sets the variable
    assert r.returncode == 0, r.stderr[-2000:]
    venv = tmp_path / "env"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)],
                   check=True, timeout=120)
    environ = {**os.environ, "DAM_SCOUR_SOURCE": str(ROOT), "PATH": f"{venv}/bin:"
               + os.environ["PATH"], "VIRTUAL_ENV": str(venv)}
    environ.pop("PYTHONPATH", None)
    r = subprocess.run(["bash", str(ROOT / "workflow" / "envs" / "sph.post-deploy.sh")],
                       env=environ, capture_output=True, text=True, timeout=300,
                       cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    r = subprocess.run([str(venv / "bin" / "python"), "-c",
                        "import dam_scour; print(dam_scour.__file__, dam_scour.__version__)"],
                       capture_output=True, text=True, timeout=60, cwd=tmp_path)
    path, version = r.stdout.split()
    assert Path(path).resolve() == (ROOT / "dam_scour" / "__init__.py").resolve()
    assert version == dam_scour.__version__


def test_parsing_sets_the_source_tree_for_the_environment():
    """What the post-deploy script reads: the workflow, parsed from its repository,
    names this source tree."""
    code = ("import os, runpy, sys; sys.argv = ['snakemake', '-n', '--quiet', 'all'];"
            "from snakemake.cli import main;"
            "import atexit; atexit.register(lambda: print('SRC', os.environ.get("
            "'DAM_SCOUR_SOURCE')));"
            "main()")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                       text=True, timeout=300)
    line = [x for x in r.stdout.splitlines() if x.startswith("SRC ")]
    assert line and Path(line[-1].split(" ", 1)[1]).resolve() == ROOT.resolve(), r.stdout[-500:]


def test_workflow_as_a_module_from_another_folder(tmp_path):
    """A study in its own folder uses the workflow as a Snakemake module (README): its
    own config, grid and results; the dry run schedules its runs."""
    (tmp_path / "grid.tsv").write_text("apron_length_mm\tbarrier_height_mm\n500\t0\n")
    config = yaml.safe_load((ROOT / "params" / "study.yaml").read_text())
    config.update(yaml.safe_load((ROOT / ".test" / "config" / "config.yaml").read_text()))
    config["grid"] = "grid.tsv"
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(config))
    (tmp_path / "Snakefile").write_text(
        'configfile: "config.yaml"\n\n\n'
        f'module scour:\n    snakefile:\n        "{ROOT / "Snakefile"}"\n'
        "    config:\n        config\n\n\n"
        "use rule * from scour as scour_*\n")
    r = snakemake(tmp_path, "-n", "--cores", "2", "scour_all")
    assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    assert scheduled(r.stdout, "scour_simulate") == 2  # one case, K = 2


def cli(*args, **kwargs):
    return subprocess.run([sys.executable, "-m", "dam_scour", *args], capture_output=True,
                          text=True, timeout=120, **kwargs)


def test_study_commands_answer_in_one_line_or_a_summary(finished):
    """On a study.nc: plot says in one line that it takes a run (exit 2); a query without
    a selection prints a short summary, not the whole dataset; a time outside the stored
    range is an error naming it; a closed pipe ends the command quietly with 0."""
    study = str(finished / "results" / "study.nc")
    r = cli("plot", study, "--out", str(finished / "p.png"))
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert r.stderr.startswith("error: RUN:") and not (finished / "p.png").exists()
    r = cli("query", study)
    assert r.returncode == 0, r.stderr
    assert 10 < len(r.stdout.splitlines()) < 200 and "--where" in r.stdout
    assert "max_scour_depth per case" in r.stdout
    r = cli("query", study, "--where", "L=0.5,H=0.05,r=0,time=5")
    assert r.returncode == 2 and "time: 5 s is outside the stored range [0, 0.3]" in r.stderr
    r = cli("query", study, "--where", "L=0.5,H=0.05,r=0,time=0.3", "--var", "bed_elevation")
    assert r.returncode == 0 and len(r.stdout.splitlines()) > 20
    # the reader closes the pipe after one line (head -1): exit 0, nothing on stderr
    proc = subprocess.Popen([sys.executable, "-m", "dam_scour", "query", study, "--all",
                             "--csv"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.readline()
    proc.stdout.close()
    assert proc.wait(timeout=120) == 0
    assert proc.stderr.read() == b""


def test_animation_target_animates_the_studys_realization(finished):
    """snakemake animation: the case and realization of config `animation` run again with
    frames every frame_interval, as the same configuration as the study's run, and its
    GIF has one image per frame (0 to 0.3 s every 0.05 s)."""
    from PIL import Image

    r = snakemake(finished, "--workflow-profile", "workflow/profiles/test", "animation")
    assert r.returncode == 0, r.stderr[-3000:]
    gif = finished / "results" / "animation" / "L500_H50_r0.gif"
    with Image.open(gif) as image:
        assert image.n_frames == 7
    again = xr.open_dataset(finished / "results" / "animation" / "L500_H50" / "r0" / "run.nc")
    study = xr.open_dataset(finished / "results" / "runs" / "L500_H50" / "r0" / "run.nc")
    assert again.attrs["config_sha256"] == study.attrs["config_sha256"]


def test_a_wrong_or_deleted_run_is_computed_again_by_the_same_command(finished):
    """Two faults that needed a manual step: a readable run.nc of another case in a
    case's place (gather refuses it, sets it aside as run.rejected.nc, and the same
    command then recomputes the case), and a deleted run.nc (the same command computes
    it again instead of "nothing to be done")."""
    runs = finished / "results" / "runs"
    own = runs / "L250_H0" / "r0" / "run.nc"
    with xr.open_dataset(own) as ds:
        expected = ds.attrs["config_sha256"]
    shutil.copy(runs / "L500_H50" / "r0" / "run.nc", own)
    r = snakemake(finished, "--workflow-profile", "workflow/profiles/test")
    assert r.returncode != 0
    assert (runs / "L250_H0" / "r0" / "run.rejected.nc").exists() and not own.exists()
    r = snakemake(finished, "--workflow-profile", "workflow/profiles/test")
    assert r.returncode == 0, r.stderr[-3000:]
    with xr.open_dataset(own) as ds:
        assert ds.attrs["config_sha256"] == expected
    (runs / "L500_H0" / "r1" / "run.nc").unlink()
    r = snakemake(finished, "--workflow-profile", "workflow/profiles/test")
    assert r.returncode == 0, r.stderr[-3000:]
    assert (runs / "L500_H0" / "r1" / "run.nc").exists()
    catalogue = pd.read_csv(finished / "results" / "catalogue.csv")
    assert all((finished / p).exists() for p in catalogue.run)


def test_closures_target_tests_the_claims_under_each_closure(finished):
    """snakemake closures on the test profile's two closures (the reference, which is the
    study itself, and Wong & Parker's law with its own threshold): the databases along a
    closure dimension, the claims under each, the robust verdicts and the optimum over
    both. The reference's claims are the study's own; the other closure's runs are new
    runs of the same seeds that carry its law."""
    r = snakemake(finished, "--workflow-profile", "workflow/profiles/test", "closures")
    assert r.returncode == 0, r.stderr[-3000:]
    results = finished / "results"
    claims = pd.read_csv(results / "closures" / "claims.csv")
    assert list(dict.fromkeys(claims.closure)) == ["reference", "wong_parker"]
    reference = claims[claims.closure == "reference"].drop(columns="closure")
    pd.testing.assert_frame_equal(reference.reset_index(drop=True),
                                  pd.read_csv(results / "claims.csv"))
    robust = pd.read_csv(results / "robust_claims.csv")
    assert len(robust) == len(reference) and (robust.closures == 2).all()
    assert set(robust.robust) <= {"holds under every closure", "refuted under every closure",
                                  "depends on the closure", "not resolved"}
    assert (robust.holds + robust.refuted + robust.not_resolved == 2).all()
    with xr.open_dataset(results / "closures" / "study.nc") as ds, \
            xr.open_dataset(results / "study.nc") as study:
        assert list(ds.closure.values) == ["reference", "wong_parker"]
        np.testing.assert_array_equal(ds.max_scour_depth.sel(closure="reference").values,
                                      study.max_scour_depth.values)
        assert json.loads(ds.attrs["closure_sets"])["wong_parker"][0] == \
            "sediment.bedload=wong_parker"
    best = json.loads((results / "closures" / "optimum.json").read_text())
    assert best["closures"] == ["reference", "wong_parker"]
    assert best["indistinguishable_union"] and "statement" in best
    # the recommended design under each closure, and whether it is the same under all
    designs = {(b["recommended"]["apron_length"], b["recommended"]["barrier_height"])
               for b in best["per_closure"].values()}
    same = best["recommended_under_every_closure"]
    assert (same is not None) == (len(designs) == 1)
    if same is not None:
        assert designs == {(same["apron_length"], same["barrier_height"])}
    resolved = yaml.safe_load(next((results / "closures" / "wong_parker" / "runs").glob(
        "*/r0/scene.resolved.yaml")).read_text())
    assert resolved["sediment"]["bedload"] == "wong_parker"
    assert resolved["sediment"]["bedload_threshold"] == "law"
    for figure in ("fig8_scour_vs_barrier_height", "fig9_scour_vs_apron_length"):
        for ext in ("png", "pdf"):
            assert (results / "closures" / f"{figure}.{ext}").stat().st_size > 10_000
    # answer_with_closures: the answer page leads with the robust claims
    r = snakemake(finished, "--workflow-profile", "workflow/profiles/test", "--config",
                  "answer_with_closures=True", "--", "results/answer.md")
    assert r.returncode == 0, r.stderr[-3000:]
    page = (results / "answer.md").read_text()
    assert page.index("## What holds under every closure") < page.index("## The optimum")
    for row in robust.itertuples():
        assert f"| {row.claim} | {row.case} | **{row.robust}** |" in page


def test_closure_effects_measure_each_variant_against_the_reference(finished):
    """snakemake closure_effects on the test profile (Wong & Parker's law and rest_speed
    twice, on two cases): one row per variant and case, each effect the difference of
    the ensemble means that the closure study's own database holds for Wong & Parker
    (its runs are shared), and a verdict from the three."""
    r = snakemake(finished, "--workflow-profile", "workflow/profiles/test",
                  "closure_effects")
    assert r.returncode == 0, r.stderr[-3000:]
    results = finished / "results"
    effects = pd.read_csv(results / "closures" / "effects.csv")
    assert list(dict.fromkeys(effects.variant)) == ["wong_parker", "rest_speed_twice"]
    assert len(effects) == 4 and (effects.realizations == 2).all()
    assert set(effects.verdict) <= {"different", "equivalent", "not resolved"}
    wp = effects[effects.variant == "wong_parker"]
    with xr.open_dataset(results / "closures" / "study.nc") as ds:
        means = ds.max_scour_depth.mean("realization") * 1000
        for row in wp.itertuples():
            sel = means.sel(apron_length=row.apron_length, barrier_height=row.barrier_height)
            want = float(sel.sel(closure="wong_parker") - sel.sel(closure="reference"))
            assert row.effect == pytest.approx(want, abs=1e-3)  # the csv's 4 digits
    assert (effects.ci_low <= effects.effect).all() and (effects.effect <= effects.ci_high).all()


# the tiny study run to 0.4 s instead of 0.3, so that resolve has a case to settle: by
# 0.4 s two cases of the 2 x 2 grid are resolved from the least and one, scouring a
# tenth of a millimetre, is not (by 0.5 or 0.6 s all three are resolved at K = 2)
RESOLVE_OVERLAY = "t_end: 0.4\nanalysis_window: [0.0, 0.4]\ndesign_margin: 1.0e-9\n"
RESOLVE_CONFIG = ("--configfiles", "params/study.yaml", ".test/config/config.yaml",
                  ".test/config/resolve.yaml")


def test_resolve_adds_realizations_only_where_the_standing_is_open(tmp_path):
    """snakemake resolve on the test profile (runs to 0.5 s), with a design margin of a
    nanometre so that no two cases are equivalent: round 0 is the study's own runs (none
    is computed again), each later round grows only the cases the round before left not
    resolved (and the least), no round plans past the budget, and every case ends
    different, equivalent or stopped by the cap or the budget."""
    project = project_copy(tmp_path)
    (project / ".test" / "config" / "resolve.yaml").write_text(RESOLVE_OVERLAY)
    r = snakemake(project, "--workflow-profile", "workflow/profiles/test",
                  "results/study.nc", *RESOLVE_CONFIG)
    assert r.returncode == 0, r.stderr[-3000:]
    results = project / "results"
    study_runs = sorted(results.glob("runs/*/r[01]/run.nc"))
    stamps = [p.stat().st_mtime_ns for p in study_runs]
    r = snakemake(project, "--workflow-profile", "workflow/profiles/test", "resolve",
                  *RESOLVE_CONFIG)
    assert r.returncode == 0, r.stderr[-3000:]
    assert [p.stat().st_mtime_ns for p in study_runs] == stamps
    rounds = [json.loads(p.read_text()) for p in
              sorted((results / "resolve").glob("round*.json"),
                     key=lambda p: int(p.stem[5:]))]
    cases = len(rounds[0]["cases"])  # the grid (an earlier test may have added a case)
    assert len(rounds) >= 2 and rounds[0]["runs"] == 2 * cases
    assert {c["realizations"] for c in rounds[0]["cases"]} == {2}
    for before, after in zip(rounds, rounds[1:], strict=False):
        k_before = {c["case"]: c["realizations"] for c in before["cases"]}
        grew = {c["case"] for c in after["cases"] if c["realizations"] > k_before[c["case"]]}
        assert grew == set(before["next"]["grow"]) and grew
        assert {c["case"] for c in before["cases"] if c["case"] in grew} <= {
            c["case"] for c in before["cases"] if c["verdict"] in ("not resolved",
                                                                    "least mean")}
    for plan in rounds:
        assert plan["added_core_h"] + plan["planned_core_h"] <= plan["budget_core_h"] + 1e-12
    decision = json.loads((results / "resolve" / "decision.json").read_text())
    assert decision["rounds"] == len(rounds)
    for case in decision["cases"]:
        assert case["stopped"] in ("resolved", "max_realizations", "budget")
        assert (case["stopped"] == "resolved") == (
            case["verdict"] in ("different", "equivalent")
            or (case["verdict"] == "least mean"
                and all(c["verdict"] != "not resolved" for c in decision["cases"])))
    table = pd.read_csv(results / "resolve" / "rounds.csv")
    assert len(table) == cases * len(rounds)
