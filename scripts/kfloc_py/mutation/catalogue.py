"""The maintained mutation list (tests/mutations.yaml): suites of tests and the mutants that
each suite must catch. A mutant is a text replacement that must match exactly once in its
file, so that a change to the code that moves the mutated line makes the list fail loudly
instead of silently testing nothing."""
from __future__ import annotations

import dataclasses
import pathlib

import yaml


class CatalogueError(ValueError):
    pass


@dataclasses.dataclass(frozen=True)
class Suite:
    """What a mutant's run builds (ninja targets) and runs (a ctest regex, pytest arguments)."""
    name: str
    build: tuple = ()
    ctest: str | None = None
    pytest: tuple = ()


@dataclasses.dataclass(frozen=True)
class Mutant:
    id: str
    file: str
    find: str
    replace: str
    suite: Suite
    bug: str                      # what a user would see if the bug shipped
    accepted: str | None = None   # why surviving is acceptable (equivalent mutant), if it is


@dataclasses.dataclass(frozen=True)
class PythonTarget:
    """A module given to the PyPI mutation tool with the tests that cover it."""
    module: str
    pytest: tuple


@dataclasses.dataclass(frozen=True)
class Catalogue:
    suites: dict
    mutants: list
    python: list


SUITE_KEYS = {"build", "ctest", "pytest"}
MUTANT_KEYS = {"id", "file", "find", "replace", "suite", "bug", "accepted"}
PYTHON_KEYS = {"module", "pytest"}


def _check_keys(entry, allowed, required, where):
    if not isinstance(entry, dict):
        raise CatalogueError(f"{where}: expected a mapping")
    unknown = set(entry) - allowed
    missing = required - set(entry)
    if unknown:
        raise CatalogueError(f"{where}: unknown key(s) {sorted(unknown)}")
    if missing:
        raise CatalogueError(f"{where}: missing key(s) {sorted(missing)}")


def _strings(value, where):
    if isinstance(value, str):
        return (value,)
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise CatalogueError(f"{where}: expected a string or a list of strings")
    return tuple(value)


def load(path: pathlib.Path) -> Catalogue:
    doc = yaml.safe_load(path.read_text())
    if not isinstance(doc, dict) or set(doc) - {"suites", "mutants", "python"}:
        raise CatalogueError(f"{path}: top level must have suites, mutants and python")
    suites = {}
    for name, entry in (doc.get("suites") or {}).items():
        where = f"{path}: suites.{name}"
        _check_keys(entry, SUITE_KEYS, set(), where)
        if "ctest" not in entry and "pytest" not in entry:
            raise CatalogueError(f"{where}: runs no test (give ctest and/or pytest)")
        suites[name] = Suite(name, _strings(entry.get("build", []), where + ".build"),
                             entry.get("ctest"), _strings(entry.get("pytest", []), where + ".pytest"))
    mutants, seen = [], set()
    for i, entry in enumerate(doc.get("mutants") or []):
        where = f"{path}: mutants[{i}]"
        _check_keys(entry, MUTANT_KEYS, MUTANT_KEYS - {"accepted"}, where)
        if entry["id"] in seen:
            raise CatalogueError(f"{where}: duplicate id {entry['id']!r}")
        seen.add(entry["id"])
        if entry["suite"] not in suites:
            raise CatalogueError(f"{where}: suite {entry['suite']!r} is not defined")
        if entry["find"] == entry["replace"]:
            raise CatalogueError(f"{where}: find and replace are the same")
        mutants.append(Mutant(entry["id"], entry["file"], entry["find"], entry["replace"],
                              suites[entry["suite"]], entry["bug"], entry.get("accepted")))
    python = []
    for i, entry in enumerate(doc.get("python") or []):
        where = f"{path}: python[{i}]"
        _check_keys(entry, PYTHON_KEYS, PYTHON_KEYS, where)
        python.append(PythonTarget(entry["module"], _strings(entry["pytest"], where + ".pytest")))
    return Catalogue(suites, mutants, python)


def apply(text: str, mutant: Mutant) -> str:
    """`text` with the mutant's replacement; CatalogueError unless `find` occurs exactly once."""
    count = text.count(mutant.find)
    if count != 1:
        raise CatalogueError(f"mutant {mutant.id}: {mutant.file} contains its `find` text "
                             f"{count} times (must be once; update tests/mutations.yaml)")
    return text.replace(mutant.find, mutant.replace)
