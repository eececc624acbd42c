"""A temporary copy of a scenario with --set KEY=VALUE overrides and --unset KEY removals
(scripts/montecarlo and scripts/indoor-experiments), so that a Monte Carlo can switch a
parameter, or leave a sensor out of an estimator, without editing the scenario file. A
removal is kept among the overrides as "-KEY"."""
from __future__ import annotations

import pathlib

import yaml


UNSET = object()   # the value of a removal


def _is_dotted(key: str) -> bool:
    return bool(key) and all(key.split("."))


def unset(key: str) -> str:
    """The overrides' entry that removes `key` (argparse type of --unset)."""
    if not _is_dotted(key) or "=" in key:
        raise ValueError(f"--unset {key!r}: expected a dotted KEY, e.g. estimator.sensors.usbl")
    return "-" + key


def as_arguments(sets: list) -> str:
    """The overrides as the command line gave them: --set KEY=VALUE ... --unset KEY."""
    return " ".join(f"--unset {item[1:]}" if item.startswith("-") else f"--set {item}" for item in sets)


def parse_set(item: str):
    """'a.b.c=VALUE' -> (['a', 'b', 'c'], VALUE parsed as YAML: false, 0.1, [1, 2]);
    '-a.b.c' -> (['a', 'b', 'c'], UNSET)."""
    if item.startswith("-"):
        unset(item[1:])   # the same check as on the command line
        return item[1:].split("."), UNSET
    key, sep, value = item.partition("=")
    if not sep or not _is_dotted(key):
        raise ValueError(f"--set {item!r}: expected KEY=VALUE with a dotted KEY, e.g. sensors.outliers=false")
    try:
        parsed = yaml.safe_load(value)
    except yaml.YAMLError as e:
        raise ValueError(f"--set {item!r}: the value is not YAML: {e}") from None
    return key.split("."), parsed


def apply_set(doc: dict, path: list, value) -> None:
    """Sets doc[path] = value; missing mappings on the way are created (a per-sensor
    override such as sensors.range3.dropout_probability), a non-mapping is an error.
    value UNSET removes doc[path], which must exist (a misspelt key is an error)."""
    if value is UNSET:
        node = doc
        for p in path[:-1]:
            node = node.get(p) if isinstance(node, dict) else None
        if not isinstance(node, dict) or path[-1] not in node:
            raise ValueError(f"--unset {'.'.join(path)}: the scenario has no such key")
        del node[path[-1]]
        return
    node = doc
    for i, p in enumerate(path[:-1]):
        nxt = node.get(p)
        if nxt is None:
            nxt = node[p] = {}
        if not isinstance(nxt, dict):
            raise ValueError(f"--set {'.'.join(path)}: {'.'.join(path[:i + 1])} is not a mapping")
        node = nxt
    node[path[-1]] = value


def derived_scenario(scenario: pathlib.Path, sets: list, directory: pathlib.Path) -> pathlib.Path:
    """The scenario with the --set overrides, written into `directory`, with its presets
    reachable the way the drivers look them up (<scenario dir>/presets)."""
    with open(scenario) as f:
        doc = yaml.safe_load(f)
    if not isinstance(doc, dict):
        raise ValueError(f"{scenario}: not a YAML mapping")
    for item in sets:
        apply_set(doc, *parse_set(item))
    out = directory / scenario.name
    with open(out, "w") as f:
        f.write(f"# {scenario} with overrides {' '.join(sets) or '(none)'} (scripts/montecarlo)\n")
        yaml.safe_dump(doc, f, sort_keys=False)
    presets = scenario.resolve().parent / "presets"
    if presets.is_dir():
        (directory / "presets").symlink_to(presets)
    return out
