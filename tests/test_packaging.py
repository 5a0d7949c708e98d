"""A plain (non-editable) install ships every package, module and shipped scenario."""

from __future__ import annotations

import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _tree_packages() -> set[str]:
    return {".".join(p.parent.relative_to(ROOT).parts)
            for top in ("handsim", "tracker") for p in (ROOT / top).rglob("__init__.py")}


def test_every_package_in_the_tree_is_listed():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
                 ["packages"])
    assert _tree_packages() <= listed
    assert "handsim.scenarios" in listed


@pytest.mark.slow
def test_built_wheel_ships_all_modules_and_scenarios(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                    str(tmp_path), str(ROOT)], check=True, capture_output=True)
    (wheel,) = tmp_path.glob("handsim-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    modules = {str(p.relative_to(ROOT)) for top in ("handsim", "tracker")
               for p in (ROOT / top).rglob("*.py")}
    assert modules <= names, sorted(modules - names)
    scenarios = {"handsim/scenarios/" + str(p.relative_to(ROOT / "scenarios"))
                 for p in (ROOT / "scenarios").rglob("*.toml")}
    assert scenarios and scenarios <= names, sorted(scenarios - names)
