"""The Snakemake study pipeline on the tiny `test` profile, end to end, in a temporary
copy of the project; the default profile's schedule; the cluster-generic profile with a
local submit command; re-runs touch only what changed."""

import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from conftest import ROOT

TEST_CONFIG = ["--configfiles", "params/study.yaml", "params/study_test.yaml"]


def project_copy(tmp: Path) -> Path:
    dest = tmp / "project"
    dest.mkdir()
    shutil.copy(ROOT / "Snakefile", dest)
    for folder in ("workflow", "params"):
        shutil.copytree(ROOT / folder, dest / folder)
    return dest


def snakemake(cwd, *args, timeout=900):
    r = subprocess.run(["snakemake", *args], cwd=cwd, capture_output=True, text=True,
                       timeout=timeout)
    return r


def scheduled(output: str, rule: str) -> int:
    m = re.search(rf"^{rule}\s+(\d+)\s*$", output, re.M)
    return int(m.group(1)) if m else 0


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    project = project_copy(tmp_path_factory.mktemp("wf"))
    r = snakemake(project, "--workflow-profile", "workflow/profiles/test")
    assert r.returncode == 0, r.stderr[-3000:]
    return project


def test_study_dataset_has_dimensions_and_provenance(finished):
    ds = xr.open_dataset(finished / "results" / "study.nc")
    for dim, n in (("apron_length", 2), ("barrier_height", 2)):
        assert ds.sizes[dim] == n
    assert {"time", "x"} <= set(ds.dims)
    assert ds.bed_elevation.dims == ("apron_length", "barrier_height", "time", "x")
    assert ds.max_scour_depth.dims == ("apron_length", "barrier_height")
    for key in ("solver_version", "git_commit", "config_sha256", "history", "Conventions"):
        assert key in ds.attrs
    # the sediment model is part of the provenance (study_case holds unyielded bed rigid)
    assert ds.attrs["sediment.unyielded"] == "rigid"
    assert ds.attrs["sediment.material"] == "pvc"
    for name, var in ds.variables.items():
        assert "units" in var.attrs, name
    assert list(ds.barrier_height.values) == [0.0, 0.05]


def test_figures_exist_and_are_not_empty(finished):
    figures = sorted((finished / "results" / "figures").glob("*.png"))
    assert len(figures) == 5
    assert all(f.stat().st_size > 10_000 for f in figures)


def test_optimum_is_the_least_scour_case(finished):
    best = json.loads((finished / "results" / "optimum.json").read_text())
    ds = xr.open_dataset(finished / "results" / "study.nc")
    table = ds.max_scour_depth
    assert best["max_scour_depth"] == pytest.approx(float(table.min()))
    assert float(table.sel(apron_length=best["apron_length"],
                           barrier_height=best["barrier_height"])) == best["max_scour_depth"]
    if best["barrier_height"] > 0:
        assert best["ratio_L_over_H"] == pytest.approx(best["apron_length"]
                                                       / best["barrier_height"])
    else:
        assert best["ratio_L_over_H"] is None


def test_catalogue_has_one_row_per_run(finished):
    import pandas as pd

    cat = pd.read_csv(finished / "results" / "catalogue.csv")
    assert len(cat) == 4 and set(cat["status"]) == {"ok"}
    for col in ("apron_length", "barrier_height", "dp", "particles", "steps", "wall_time_s",
                "max_scour_depth", "solver_version"):
        assert col in cat


TINY_LADDER = """
convergence:
  cases: [[500, 0]]
  dp_um: [25000, 20000, 12500]
  profile_time: 0.3
  formal_order: 2.0
  scour_reach: 1.0
  knobs: {case: [500, 0], dp_um: 25000, cfl: [0.2, 0.3], coefsound: [20]}
"""


def test_convergence_target_on_a_tiny_ladder(finished):
    """`snakemake convergence` end to end on a three-level ladder of 0.3 s runs: one table
    row per level with its cost, the order/GCI row, the knob table, and the figures."""
    (finished / "params" / "conv_test.yaml").write_text(TINY_LADDER)
    r = snakemake(finished, "convergence", "--cores", "2", *TEST_CONFIG,
                  "params/conv_test.yaml")
    assert r.returncode == 0, r.stderr[-3000:]
    res = finished / "results"
    with xr.open_dataset(res / "convergence.nc") as ds:
        assert list(ds.dp.values) == [0.0125, 0.02, 0.025]
        assert np.all(ds.wall_time_s.values > 0) and np.all(ds.steps.values > 0)
        for name in ("bed_l2_from_finest", "bed_l2_scour_zone"):
            assert float(ds[name].sel(case="L500_H0", dp=0.0125)) == 0.0
            assert np.all(np.isfinite(ds[name].values))
    gci = pd.read_csv(res / "convergence_gci.csv")
    assert list(gci.case) == ["L500_H0"] and gci.finest_dp[0] == 0.0125
    # at 0.3 s the surge has not yet scoured the bed (S = 0 on every level: 'converged');
    # the order and GCI arithmetic is tested on manufactured sequences in test_convergence
    assert gci.kind[0] in ("monotone", "oscillatory", "divergent", "converged")
    assert np.isfinite(gci.uncertainty[0]) or gci.kind[0] == "divergent"
    assert len(pd.read_csv(res / "knobs.csv")) == 2
    for name in ("convergence_cost_vs_error", "fig8_scour_vs_barrier_height_gci",
                 "fig9_scour_vs_apron_length_gci"):
        assert (res / "figures" / f"{name}.png").stat().st_size > 10_000


def test_nothing_to_redo_then_only_the_new_case(finished):
    r = snakemake(finished, "-n", *TEST_CONFIG)
    assert r.returncode == 0 and scheduled(r.stdout, "simulate") == 0, r.stdout[-2000:]
    grid = finished / "params" / "study_grid_test.tsv"
    grid.write_text(grid.read_text() + "750\t50\n")
    r = snakemake(finished, "-n", *TEST_CONFIG)
    assert scheduled(r.stdout, "simulate") == 1, r.stdout[-2000:]


def test_default_profile_schedules_fifteen_runs(tmp_path):
    project = project_copy(tmp_path)
    r = snakemake(project, "-n")
    assert r.returncode == 0, r.stderr[-2000:]
    assert scheduled(r.stdout, "simulate") == 15
    # 15 one-thread cases on 2 cores: seven pairs, and the last case of the grid alone
    # on both cores instead of on one (fill_last_round)
    r = snakemake(project, "-n", "--cores", "2")  # a dry run takes no cores from the profile
    jobs = re.findall(r"rule simulate:\n((?:\s+.*\n)+)", r.stdout)
    two = [j for j in jobs if re.search(r"^\s*threads: 2$", j, re.M)]
    assert len(jobs) == 15 and len(two) == 1 and "case=L750_H100" in two[0]
    r = snakemake(project, "-n", "--cores", "2", "--config", "fill_last_round=false")
    assert "threads: 2" not in r.stdout


def test_lint_is_clean():
    r = snakemake(ROOT, "--lint")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]


def test_cluster_generic_profile_submits_and_completes(tmp_path):
    """The cluster profile, with its local submit command, runs two cases for real."""
    project = project_copy(tmp_path)
    grid = project / "params" / "study_grid_test.tsv"
    grid.write_text("apron_length_mm\tbarrier_height_mm\n250\t0\n500\t50\n")
    r = snakemake(project, "results/study.nc", "--workflow-profile",
                  "workflow/profiles/cluster-generic", *TEST_CONFIG)
    assert r.returncode == 0, r.stderr[-3000:]
    ds = xr.open_dataset(project / "results" / "study.nc")
    for L, H in ((0.25, 0.0), (0.5, 0.05)):  # the two cases run; the others are NaN
        assert np.isfinite(float(ds.max_scour_depth.sel(apron_length=L, barrier_height=H)))
    assert int(np.isnan(ds.max_scour_depth.values).sum()) == 2
