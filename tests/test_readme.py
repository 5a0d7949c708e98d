"""README.md's commands and snippets run as a user runs them: a README command that fails is a bug.

How README.md's fenced code blocks are read:

* ``sh``: shell commands, one a line (a line ending in ``\\`` continues on the next; a trailing
  ``# comment`` is the shell's); each must exit 0.
* ``python``: a snippet, run with this interpreter.
* ``<!-- file: PATH -->`` on the line before a block: a file the README asks the user to write
  (a tracker module, a scenario); it is written to PATH, and not run.
* ``<!-- needs: WHAT -->`` on the line before a block: it needs hardware a test machine lacks,
  WHAT one of :data:`HARDWARE`; it is not run.
* ``text``: not run (a tree, an output).

The blocks run in document order in one temporary working directory, so each sees the files
the ones before it wrote and nothing in the checkout is written. The quick start's ``python3 -m
venv .venv && .venv/bin/pip install ...`` is not run (it would build a venv each time): the
tests' command must be exactly the line ``.ci/run`` runs, the bench's install the same but for
the ``[test]`` extra, and what follows the install runs with ``.venv/bin`` mapped to this
interpreter's bin directory. The tests' own ``python -m pytest`` is the suite this file belongs
to, which CI runs verbatim, so it is checked, not run.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
CI = ROOT / ".ci" / "run"
#: What a block may need that a test machine lacks.
HARDWARE = {"webcam", "network camera", "two machines"}
LANGUAGES = {"sh", "python", "toml", "text"}
MARK = re.compile(r"<!--\s*(needs|file):\s*(.+?)\s*-->")
#: The quick start's prefix: a new venv and the project installed into it.
VENV = "python3 -m venv .venv && "
#: [s] one command's bound: the slowest, the quick-start bench, takes 20-50 s on 2 cores.
COMMAND_TIMEOUT_S = 600


@dataclass(frozen=True)
class Block:
    """One fenced code block: its language, text, first line (1-based) and mark."""

    lang: str
    text: str
    line: int
    needs: str | None = None
    file: str | None = None


def read_blocks(text: str) -> list[Block]:
    lines = text.splitlines()
    out, k = [], 0
    while k < len(lines):
        if not lines[k].startswith("```"):
            k += 1
            continue
        start, lang = k, lines[k][3:].strip()
        end = next(j for j in range(k + 1, len(lines)) if lines[j].strip() == "```")
        before = next((lines[j] for j in range(start - 1, -1, -1) if lines[j].strip()), "")
        mark = MARK.fullmatch(before.strip())
        kind, value = mark.groups() if mark else (None, None)
        out.append(Block(lang, "\n".join(lines[start + 1:end]) + "\n", start + 1,
                         needs=value if kind == "needs" else None,
                         file=value if kind == "file" else None))
        k = end + 1
    return out


def commands(block: Block) -> list[str]:
    """The shell commands of an ``sh`` block, continuation lines joined."""
    out, pending = [], ""
    for raw in block.text.splitlines():
        line = pending + raw.strip()
        if line.endswith("\\"):
            pending = line[:-1] + " "
            continue
        pending = ""
        if line and not line.startswith("#"):
            out.append(line)
    return out


def ci_line() -> str:
    lines = [ln for ln in CI.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    return lines[-1].strip()


BLOCKS = read_blocks(README.read_text())


def test_every_block_is_known_and_marked():
    assert BLOCKS, "README.md has no code blocks"
    for b in BLOCKS:
        assert b.lang in LANGUAGES, f"README.md:{b.line}: unknown block language {b.lang!r}"
        assert b.needs is None or b.needs in HARDWARE, \
            f"README.md:{b.line}: needs {b.needs!r}, not one of {sorted(HARDWARE)}"
        assert b.lang != "toml" or b.file, \
            f"README.md:{b.line}: a TOML example must be a file the README uses (<!-- file: -->)"
        assert b.file is None or not Path(b.file).is_absolute() and ".." not in Path(b.file).parts


def test_quick_start_installs_as_ci_does():
    ci = ci_line()
    quick = [c for b in BLOCKS if b.lang == "sh" for c in commands(b) if c.startswith(VENV)]
    assert ci in quick, f"README's test command is not .ci/run's: {ci!r}"
    venv, install, _ = ci.split(" && ")
    for cmd in quick:
        parts = cmd.split(" && ")
        assert parts[0] == venv and parts[1] in (install, install.replace(" '.[test]'", " .")), \
            f"README installs otherwise than .ci/run: {cmd!r}"


def test_links_to_files_resolve():
    for target in re.findall(r"\]\(([^)#:]+)\)", README.read_text()):
        assert (ROOT / target).exists(), f"README.md links to a missing file: {target}"


def _run_shell(cmd: str, work: Path, env: dict) -> None:
    if cmd.startswith(VENV):
        parts = cmd.split(" && ")[2:]  # the venv and the install are checked above
        if parts == [".venv/bin/python -m pytest"]:
            return  # the suite this test is part of, run by CI verbatim
        cmd = " && ".join(parts)
    assert not re.search(r"(^|\s)pip(3)? install", cmd), \
        f"a README command installs packages; make it prose or mark it: {cmd!r}"
    done = subprocess.run(["bash", "-c", "set -euo pipefail\n" + cmd], cwd=work, env=env,
                          capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
    assert done.returncode == 0, (f"README command failed ({done.returncode}): {cmd}\n"
                                  f"{done.stdout[-2000:]}\n{done.stderr[-3000:]}")


def _run_python(block: Block, work: Path, env: dict) -> None:
    done = subprocess.run([sys.executable, "-"], input=block.text, cwd=work, env=env,
                          capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
    assert done.returncode == 0, (f"README.md:{block.line}: the snippet failed\n"
                                  f"{done.stdout[-2000:]}\n{done.stderr[-3000:]}")


@pytest.mark.slow
def test_readme_commands_run(tmp_path):
    bindir = Path(sys.executable).parent
    if not (bindir / "handtrack").exists():
        pytest.skip(f"handtrack is not installed beside {sys.executable}")
    (tmp_path / ".venv").mkdir()
    (tmp_path / ".venv" / "bin").symlink_to(bindir, target_is_directory=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PATH"] = f"{bindir}{os.pathsep}{env.get('PATH', '')}"
    env["MPLBACKEND"] = "Agg"
    ran = 0
    for b in BLOCKS:
        if b.needs or b.lang == "text":
            continue
        if b.file:
            path = tmp_path / b.file
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(b.text)
        elif b.lang == "python":
            _run_python(b, tmp_path, env)
            ran += 1
        elif b.lang == "sh":
            for cmd in commands(b):
                _run_shell(cmd, tmp_path, env)
                ran += 1
    assert ran, "no README command ran"
    # The quick start's bench wrote where the user ran it, not into the checkout.
    assert (tmp_path / "results" / "results.json").is_file()


def _rows(text: str, header: str) -> dict[str, list[str]]:
    """{first cell: cells} of the Markdown table whose header row starts with ``header``."""
    lines = text.splitlines()
    start = next(k for k, ln in enumerate(lines) if ln.startswith(header))
    rows = {}
    for ln in lines[start + 2:]:
        if not ln.startswith("|"):
            break
        cells = [c.strip() for c in ln.strip("|").split("|")]
        rows[cells[0]] = cells[1:]
    return rows


def test_results_table_is_docs_results_own():
    """README's short results table prints docs/results.md's figures, never other ones."""
    short = _rows(README.read_text(), "| tracker | total |")
    docs = (ROOT / "docs" / "results.md").read_text()
    table2 = _rows(docs, "| tracker | 000 |")  # the first: tracked frames per type
    shares = _rows(docs[docs.index("95 % bootstrap interval"):], "| tracker | 000 |")
    assert short.keys() == {"guided", "htfoa", "fof", "msepf", "camshift"}
    for name, (total, share, interval, on_hand) in short.items():
        assert table2[name][8:11] == [total, share, on_hand], name
        low, high = interval.rstrip(" %").split("-")
        assert shares[name][-1] == f"{share} [{low}, {high}] / " + shares[name][-1].split(" / ")[1]
