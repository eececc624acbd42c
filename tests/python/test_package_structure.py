"""The structure rules of scripts/kfloc_py (its __init__.py), checked on the source with
ast, without importing anything:
- every import inside the package is relative;
- no module uses another module's private name (`from .x import _y`, `x._y`);
- there is no import circle between modules, counting imports inside functions;
- a subpackage imports only from the subpackages below it (one-way dependencies)."""
import ast
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "scripts" / "kfloc_py"
NAME = "kfloc_py"
# Each subpackage with the ones it may import from.
LAYERS = {
    "common": set(),
    "logs": {"common"},
    "sensors": {"common", "logs"},
    "evaluation": {"common", "logs", "sensors"},
    "montecarlo": {"common", "logs", "sensors", "evaluation"},
    "launch": {"common"},
    "mutation": set(),
}


def _modules():
    """{dotted module name: (path, is a package)} of every file of the package."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        package = parts[-1] == "__init__"
        out[".".join(parts[:-1] if package else parts)] = (path, package)
    return out


MODULES = _modules()


def _is_ours(dotted):
    return dotted == NAME or dotted.startswith(NAME + ".")


def _imports(module):
    """(line, imported module, imported names (None for `import x`), its local name for
    `import x as y`, absolute?) of every import of the package's own modules in `module`,
    relative ones resolved."""
    path, package = MODULES[module]
    tree = ast.parse(path.read_text(), str(path))
    here = module.split(".") if package else module.split(".")[:-1]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if _is_ours(alias.name):
                    yield node.lineno, alias.name, None, alias.asname, True
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[:len(here) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if _is_ours(target):
                yield node.lineno, target, node.names, None, node.level == 0


def _edges(module):
    """{(line, imported module)}: a name imported from a package that is one of its
    modules counts as an import of that module."""
    out = set()
    for line, target, names, _, _ in _imports(module):
        out.add((line, target))
        for alias in names or ():
            sub = f"{target}.{alias.name}"
            if sub in MODULES:
                out.add((line, sub))
    return out


def test_every_import_inside_the_package_is_relative():
    absolute = [f"{MODULES[m][0].relative_to(ROOT)}:{line}: import of {target}"
                for m in MODULES for line, target, _, _, is_absolute in _imports(m) if is_absolute]
    assert not absolute, "\n".join(absolute)


def test_no_module_uses_another_modules_private_name():
    def private(name):
        return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))

    found = []
    for m in MODULES:
        path = MODULES[m][0]
        bound = set()  # local names of our modules in this file
        for line, target, names, asname, _ in _imports(m):
            if names is None:
                bound.add(asname or target.split(".")[0])
            for alias in names or ():
                if f"{target}.{alias.name}" in MODULES:
                    bound.add(alias.asname or alias.name)
                elif private(alias.name):
                    found.append(f"{path.relative_to(ROOT)}:{line}: from {target} import {alias.name}")
        for node in ast.walk(ast.parse(path.read_text())):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                    and node.value.id in bound and private(node.attr)):
                found.append(f"{path.relative_to(ROOT)}:{node.lineno}: {node.value.id}.{node.attr}")
    assert not found, "\n".join(sorted(found))


def test_no_import_circle():
    graph = {m: {t for _, t in _edges(m) if t != m} for m in MODULES}
    state, stack, circles = {}, [], []

    def visit(m):  # depth first; a module met again while on the stack closes a circle
        state[m] = "open"
        stack.append(m)
        for t in sorted(graph[m]):
            if state.get(t) == "open":
                circles.append(" -> ".join(stack[stack.index(t):] + [t]))
            elif t not in state:
                visit(t)
        stack.pop()
        state[m] = "done"

    for m in sorted(graph):
        if m not in state:
            visit(m)
    assert not circles, "\n".join(circles)


def test_subpackages_depend_one_way():
    wrong = []
    for m in MODULES:
        parts = m.split(".")
        if len(parts) == 1:
            continue  # kfloc_py/__init__.py
        own = parts[1]
        assert own in LAYERS, f"{m}: every module belongs to a subpackage of LAYERS"
        for line, target in sorted(_edges(m)):
            other = target.split(".")[1] if "." in target else None
            if other and other != own and other not in LAYERS[own]:
                wrong.append(f"{MODULES[m][0].relative_to(ROOT)}:{line}: {own}/ imports {target}")
    assert not wrong, "\n".join(wrong)
