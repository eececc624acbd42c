"""tests/mutations.yaml stays applicable: every mutant's `find` text occurs exactly once in
its file (a refactor that moves a mutated line fails here, in the normal test run, instead of
in the next scripts/mutate), every suite names test files that exist, and the list loader
refuses what would test nothing. Running the mutants is scripts/mutate's job (docs/testing.md)."""
import pathlib

import pytest

from kfloc_py.mutation import catalogue as cat

ROOT = pathlib.Path(__file__).resolve().parents[2]
LIST = ROOT / "tests" / "mutations.yaml"


def test_every_mutant_applies_exactly_once_and_changes_its_file():
    catalogue = cat.load(LIST)
    assert len(catalogue.mutants) >= 30
    for m in catalogue.mutants:
        text = (ROOT / m.file).read_text()
        assert cat.apply(text, m) != text, m.id


def test_every_suite_runs_tests_that_exist():
    catalogue = cat.load(LIST)
    for suite in catalogue.suites.values():
        for arg in suite.pytest:
            if arg.startswith("tests/"):
                assert (ROOT / arg).is_file(), (suite.name, arg)
    for target in catalogue.python:
        assert (ROOT / target.module).is_file(), target.module


def test_a_find_text_that_does_not_occur_once_is_an_error(tmp_path):
    m = cat.load(LIST).mutants[0]
    with pytest.raises(cat.CatalogueError, match="0 times"):
        cat.apply("nothing here", m)
    with pytest.raises(cat.CatalogueError, match="2 times"):
        cat.apply(m.find + m.find, m)


@pytest.mark.parametrize("body,message", [
    ("suites: {s: {build: [x]}}\nmutants: []\n", "runs no test"),
    ("suites: {s: {ctest: a}}\nmutants:\n  - {id: a, file: f, find: x, replace: x, suite: s, bug: b}\n",
     "find and replace are the same"),
    ("suites: {s: {ctest: a}}\nmutants:\n  - {id: a, file: f, find: x, replace: y, suite: t, bug: b}\n",
     "suite 't' is not defined"),
    ("suites: {s: {ctest: a}}\nmutants:\n  - {id: a, file: f, find: x, replace: y, suite: s}\n",
     "missing key"),
    ("suites: {s: {ctest: a, tests: b}}\n", "unknown key"),
])
def test_the_loader_refuses_a_list_that_would_test_nothing(tmp_path, body, message):
    path = tmp_path / "m.yaml"
    path.write_text(body)
    with pytest.raises(cat.CatalogueError, match=message):
        cat.load(path)
