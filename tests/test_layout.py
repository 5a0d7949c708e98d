"""The architecture as the tree shows it: lower layers never import higher ones, no circles."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: Each layer and the layers it must never import.
FORBIDDEN = {
    "handsim.world": ("handsim.io", "handsim.render", "handsim.eval", "handsim.env",
                      "handsim.cli", "tracker"),
    "handsim.io": ("handsim.render", "handsim.eval", "handsim.env", "handsim.cli", "tracker"),
    "handsim.render": ("handsim.eval", "handsim.env", "handsim.cli", "tracker"),
    "handsim.env": ("handsim.eval", "handsim.cli"),
    "handsim.eval": ("handsim.cli",),
    "handsim.eval.formats": ("handsim.eval.scoring", "handsim.eval.bench", "handsim.eval.fidelity",
                             "handsim.eval.live"),
    "handsim.eval.scoring": ("handsim.eval.bench", "handsim.eval.fidelity", "handsim.eval.live"),
    "tracker": ("handsim",),
}
#: What a layer may import of a layer it must not: the face cascade, a vision utility that
#: imports nothing but OpenCV and scikit-image, serves the trackers and the simulator's inputs.
SHARED = {"handsim.io": ("tracker.face",)}


def _modules() -> dict[str, Path]:
    out = {}
    for package in ("handsim", "tracker"):
        for path in (ROOT / package).rglob("*.py"):
            parts = path.relative_to(ROOT).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            out[name] = path
    return out


def _imports(name: str, path: Path, known: set[str]) -> set[str]:
    """Project modules ``name`` imports, anywhere in its body (deferred imports count too)."""
    found = set()
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[:len(package.split(".")) - node.level + 1]
                                + ([base] if base else []))
            targets = [f"{base}.{a.name}" for a in node.names] + [base]
        else:
            continue
        for t in targets:
            while t and t not in known:
                t = t.rpartition(".")[0]
            if t and t != name:
                found.add(t)
    return found


def _graph() -> dict[str, set[str]]:
    mods = _modules()
    return {n: _imports(n, p, set(mods)) for n, p in mods.items()}


def _within(module: str, layer: str) -> bool:
    return module == layer or module.startswith(layer + ".")


@pytest.mark.parametrize("layer", sorted(FORBIDDEN))
def test_lower_layers_never_import_higher_ones(layer):
    bad = [f"{m} imports {t}" for m, targets in _graph().items() if _within(m, layer)
           for t in targets for f in FORBIDDEN[layer]
           if _within(t, f) and not _within(t, layer) and t not in SHARED.get(layer, ())]
    assert not bad, bad


def test_the_shared_face_cascade_imports_nothing_of_its_package():
    assert _graph()["tracker.face"] == set()


def test_no_import_circles():
    graph = _graph()
    # A package's __init__ re-exporting its own modules is not a circle between modules.
    edges = {m: {t for t in ts if not (t.count(".") < m.count(".") and _within(m, t))}
             for m, ts in graph.items()}
    state: dict[str, int] = {}
    cycles = []

    def visit(node, stack):
        state[node] = 1
        for t in sorted(edges.get(node, ())):
            if state.get(t) == 1:
                cycles.append(stack[stack.index(t):] + [t])
            elif t not in state:
                visit(t, stack + [t])
        state[node] = 2

    for m in sorted(edges):
        if m not in state:
            visit(m, [m])
    assert not cycles, cycles


def test_eval_holds_only_subpackages():
    """``handsim.eval`` is cut along its concerns: no module sits directly in it."""
    loose = sorted(p.name for p in (ROOT / "handsim" / "eval").glob("*.py")
                   if p.name != "__init__.py")
    assert loose == []


def test_modules_stay_readable():
    """No module much over 300 lines: a longer one has seams to cut along."""
    long = {n: len(p.read_text().splitlines()) for n, p in _modules().items()}
    assert {n: k for n, k in long.items() if k > 340} == {}
