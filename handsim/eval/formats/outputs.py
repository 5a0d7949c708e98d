"""Outputs that never destroy an input: paths checked before any work, files renamed into place.

Every command resolves its paths first (:func:`check_distinct`, :func:`output_file`,
:func:`empty_folder`) and refuses in one line when an output is an input or another output, or
cannot be written. A file written once goes to a temporary name beside its target and is renamed
over it only when complete (:func:`atomic`), so an interrupted or failed command leaves the
previous file, or none, never half of one.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator, Mapping
from pathlib import Path

from handsim.errors import HandsimError


def _same(a: Path, b: Path) -> bool:
    if a.exists() and b.exists():
        return os.path.samefile(a, b)
    return a.resolve() == b.resolve()


def _inside(path: Path, folder: Path) -> bool:
    return folder.is_dir() and path.resolve().is_relative_to(folder.resolve())


def check_distinct(inputs: Mapping[str, Path | None], outputs: Mapping[str, Path | None]) -> None:
    """Refuse when an output is an input, another output, or lies inside an input folder.

    Keys are the option names as the user typed them (``--out``); links are resolved.
    """
    ins = {k: Path(v) for k, v in inputs.items() if v is not None}
    outs = {k: Path(v) for k, v in outputs.items() if v is not None}
    for name, out in outs.items():
        for src_name, src in ins.items():
            if _same(out, src) or _inside(out, src):
                raise HandsimError(f"{name} {out} would overwrite the input {src_name} {src}; "
                                   f"give {name} another name")
    names = list(outs)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if _same(outs[a], outs[b]):
                raise HandsimError(f"{a} and {b} are the same file ({outs[a]}); give each "
                                   "output its own name")


def output_file(option: str, path: str | Path, suffixes: tuple[str, ...] = ()) -> Path:
    """``path`` as a file this command can create: not a folder, in a writable folder, with one
    of ``suffixes`` (lower case, with the dot) when given."""
    path = Path(path)
    if suffixes and path.suffix.lower() not in suffixes:
        raise HandsimError(f"{option} {path}: the name must end in {' or '.join(suffixes)}")
    if path.is_dir():
        raise HandsimError(f"{option} {path} is a folder; give a file name inside it")
    _writable_folder(option, path, path.parent)
    return path


def output_folder(option: str, path: str | Path) -> Path:
    """``path`` as a folder this command can create or write into."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise HandsimError(f"{option} {path} is a file; give a folder name")
    parent = path if path.is_dir() else path.parent
    _writable_folder(option, path, parent)
    return path


def empty_folder(option: str, path: str | Path) -> Path:
    """``path`` as a new or empty folder (frames from two runs must never mix)."""
    path = output_folder(option, path)
    if path.is_dir() and any(path.iterdir()):
        raise HandsimError(f"{option} {path} already holds files; give a new or empty folder")
    return path


def _writable_folder(option: str, path: Path, folder: Path) -> None:
    if not folder.is_dir():
        raise HandsimError(f"{option} {path}: folder {folder} does not exist; create it first")
    try:  # the only sure test (root passes os.access everywhere, a read-only mount does not)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise HandsimError(f"{option} {path}: cannot write in {folder} "
                           f"({exc.strerror.lower()})") from None


def partial_name(path: Path) -> Path:
    """The temporary name a file is written under: hidden, beside it, same suffix (OpenCV picks
    a container by the suffix)."""
    return path.with_name(f".{path.stem}.partial-{os.getpid()}{path.suffix}")


@contextlib.contextmanager
def atomic(path: Path) -> Iterator[Path]:
    """Yield a temporary path to write; rename it to ``path`` when the block ends normally,
    remove it when the block raises."""
    tmp = partial_name(Path(path))
    try:
        yield tmp
        if not tmp.exists():
            raise HandsimError(f"cannot write {path}: nothing was written")
        os.replace(tmp, path)
    finally:
        if tmp.is_dir():
            shutil.rmtree(tmp)
        elif tmp.exists():
            tmp.unlink()
