"""The package's layout mirrors the core's and its imports point one way.

Read from the source with ast: every import a module makes when it is
imported (function-local and type-checking imports do not count), resolved
to the package's modules.
"""

import ast
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "python" / "zpm"
LAYERS = ("manifold", "planar", "spatial", "planning", "execution", "experiments", "visualization", "tools")


def _module_name(path: pathlib.Path) -> str:
    parts = ("zpm",) + path.relative_to(PACKAGE).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _top_level_imports(tree: ast.Module):
    """Import nodes run at import time: the module's body, its try and if blocks, but not ``if TYPE_CHECKING``."""
    pending = list(tree.body)
    while pending:
        node = pending.pop()
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        elif isinstance(node, ast.If) and "TYPE_CHECKING" not in ast.unparse(node.test):
            pending += node.body + node.orelse
        elif isinstance(node, ast.Try):
            pending += node.body + node.orelse + node.finalbody + [n for h in node.handlers for n in h.body]


def import_graph() -> dict[str, set[str]]:
    modules = {_module_name(p): p for p in PACKAGE.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
        edges = set()
        for node in _top_level_imports(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            else:
                base = package.split(".")
                base = base[:len(base) - node.level + 1] if node.level else []
                source = ".".join(base + ([node.module] if node.module else []))
                targets = [f"{source}.{a.name}" if f"{source}.{a.name}" in modules else source for a in node.names]
            edges |= {t for t in targets if t in modules and t != "zpm"}  # the root's names are there first
        graph[name] = edges
    return graph


def test_the_subpackages_mirror_the_core():
    core = {p.name for p in (ROOT / "cpp" / "include" / "zpm").iterdir()} - {"math"}
    assert core <= set(LAYERS)
    for layer in LAYERS:
        assert (PACKAGE / layer / "__init__.py").is_file(), layer


def test_no_import_cycles():
    graph = import_graph()
    state: dict[str, int] = {}

    def visit(module: str, trail: list[str]) -> None:
        state[module] = 1
        for target in sorted(graph[module]):
            if state.get(target) == 1:
                raise AssertionError("import cycle: " + " -> ".join(trail[trail.index(target):] + [target]))
            if target not in state:
                visit(target, trail + [target])
        state[module] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])


def test_layers_import_downwards_only():
    # The library's layers never import the experiments, the figures or the command line; the figures never
    # import an experiment (they draw what they are given).
    above = {"experiments": ("experiments", "tools"), "visualization": ("experiments", "tools", "visualization"),
             "tools": ("tools", "__main__")}
    for module, targets in import_graph().items():
        layer = module.split(".")[1] if module.count(".") else ""
        for target in targets:
            target_layer = target.split(".")[1]
            if target_layer in above:
                assert layer in above[target_layer], f"{module} imports {target}"
        if layer == "visualization":
            assert not any(t.startswith("zpm.experiments") for t in targets), module


def test_the_graph_sees_imports():
    # Guards the tests above: an empty graph would pass them on any layout.
    graph = import_graph()
    assert "zpm.manifold.robot" in graph["zpm.planar.models"]
    assert "zpm.visualization.figures" in graph["zpm.visualization.animation"]
    assert sum(map(len, graph.values())) > 100
