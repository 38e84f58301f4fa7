"""The documents a user reads: the README is short and holds no results, the reference
pages hold no history, and the generated pages match the files they are generated from."""

import importlib.util
import re

import pytest
import yaml
from conftest import ROOT

from dam_scour.analysis.validation import validation_page

# a commit hash: 7-40 hex characters with at least one letter and one digit
HASH = re.compile(r"\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}\b")
REFERENCE_PAGES = ("model", "sediment_model", "bed_measure", "uncertainty", "study",
                   "interfaces", "performance", "closures")


def test_the_hash_pattern_finds_a_hash_and_nothing_else():
    """The companion of the checks below: the pattern must see a hash to be of any use."""
    assert HASH.search("code 5b4e1a8 ran it") and HASH.search("commit 7f177edf2fb909ae0e23")
    assert not HASH.search("dp = 0.008333, 1000000 steps, deadbeef, 2026-12-20")


def test_readme_is_short_and_holds_no_results():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 200
    assert not HASH.search(text), HASH.search(text)
    assert "| L (m) \\ H (mm)" not in text  # result tables live in results/answer.md
    assert "results/answer.md" in text


@pytest.mark.parametrize("page", REFERENCE_PAGES)
def test_reference_pages_hold_no_commit_hashes(page):
    text = (ROOT / "docs" / f"{page}.md").read_text()
    assert not HASH.search(text), HASH.search(text)


def test_validation_page_matches_its_records():
    """docs/validation.md is what the rule renders from docs/validation/*.csv."""
    want = validation_page(ROOT / "docs" / "validation")
    assert (ROOT / "docs" / "validation.md").read_text() == want, \
        "stale: run snakemake --cores 1 docs/validation.md"


def _leaves(tree, schema, prefix=""):
    """The documented keys of a config: a mapping whose schema names its keys is walked
    into, a free mapping (names the user chooses, as closures.variants) is one key."""
    for key, value in tree.items():
        node = schema.get("properties", {}).get(key, {})
        if isinstance(value, dict) and "properties" in node:
            yield from _leaves(value, node, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}"


def test_params_readme_documents_every_key_of_the_study():
    spec = importlib.util.spec_from_file_location(
        "params_readme", ROOT / "workflow" / "scripts" / "params_readme.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    config = yaml.safe_load((ROOT / "params" / "study.yaml").read_text())
    text = (ROOT / "params" / "README.md").read_text()
    assert text == module.render(schema, config), "stale: snakemake --cores 1 params/README.md"
    documented = {name: description for name, _, description in module.rows(schema, config)}
    for key in _leaves(config, schema):
        assert documented.get(key), f"params/study.yaml key {key} has no description"


def test_the_closure_ledger_is_rendered_from_its_effects_record():
    """docs/closures.md is what the rule renders from its template and the committed
    effects record; every variant the template names is in the record, which holds
    the reference's K >= 3 realizations per case (the issue's floor for an interval
    worth reading)."""
    import pandas as pd

    from dam_scour.analysis.ledger import render_ledger

    effects = pd.read_csv(ROOT / "docs" / "validation" / "closure_effects.csv")
    admission = pd.read_csv(ROOT / "docs" / "validation" / "flume_admission.csv")
    template = (ROOT / "workflow" / "templates" / "closures.md").read_text()
    assert (ROOT / "docs" / "closures.md").read_text() == render_ledger(
        template, effects, admission), "stale: run snakemake --cores 1 docs/closures.md"
    # every variant of the closure study has its admission verdict on the page
    config = yaml.safe_load((ROOT / "params" / "study.yaml").read_text())
    assert list(admission.variant) == list(config["closures"]["variants"])
    assert (effects.realizations >= 3).all()


def test_the_closure_ledger_lists_every_sediment_key_with_its_default():
    """docs/closures.md has a row for every key of a scene's sediment: block, and the
    default it states is the schema's (a number or a choice; None reads as derived)."""
    from dam_scour.scene.schema import SCHEMA

    rows = {}
    for line in (ROOT / "docs" / "closures.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("| `") and len(cells) > 2:
            rows[cells[0].strip("`")] = cells[1]
    missing = [k for k in SCHEMA["sediment"] if k not in rows]
    assert not missing, missing
    for key, param in SCHEMA["sediment"].items():
        default = param.default
        if isinstance(default, str) and key != "material":
            assert f"`{default}`" in rows[key], (key, rows[key])
        elif isinstance(default, float):
            assert f"{default:g}" in rows[key].replace(" m/s", "").replace(" m", ""), \
                (key, rows[key])
