"""Names handed to OpenCV, checked first: it takes them as UTF-8 and crashes the process (a
segfault, not an error) on any other byte, and it blocks in C, deaf to signals, on a FIFO,
socket or device given as a file. Each is refused here in one line before any work, so nothing
is left half written.

(``tracker.live.capture`` checks the trackers' sources the same way: ``tracker`` imports
nothing of ``handsim``.)
"""

from __future__ import annotations

import os
import stat

from handsim.errors import HandsimError


def shown(path: str | os.PathLike) -> str:
    """``path`` printable: a byte that is not UTF-8 as ``\\xNN``."""
    return os.fsencode(path).decode("utf-8", "backslashreplace")


def opencv_name(what: str, path: str | os.PathLike) -> str:
    """``path`` as the str OpenCV takes (``what`` names it in the error: ``--out``, ``plate``);
    :class:`HandsimError` if it holds a byte that is not UTF-8, or a NUL."""
    name = os.fspath(path)
    try:
        name.encode("utf-8")
    except UnicodeEncodeError:
        raise HandsimError(f"{what} {shown(name)}: the name holds a byte that is not UTF-8, "
                           "which OpenCV cannot take; rename it (or its folder)") from None
    if "\0" in name:
        raise HandsimError(f"{what} {name!r}: a name cannot hold a NUL character")
    return name


def opencv_input(what: str, path: str | os.PathLike, folder: bool = False) -> str:
    """``path`` as a name OpenCV can read: a regular file (or, with ``folder``, a folder), or
    nothing yet (the caller says it is missing, with its own hint); :class:`HandsimError` for
    a FIFO, socket or device, and for a name OpenCV cannot take."""
    name = opencv_name(what, path)
    try:
        mode = os.stat(name).st_mode
    except FileNotFoundError:
        return name
    except OSError as exc:
        raise HandsimError(f"{what} {name}: cannot read it ({exc.strerror.lower()})") from None
    if not (stat.S_ISREG(mode) or folder and stat.S_ISDIR(mode)):
        raise HandsimError(f"{what} {name} is {_kind(mode)}, not a file OpenCV can read; give "
                           "a video file" + (" or a folder of images" if folder else ""))
    return name


def _kind(mode: int) -> str:
    return "a FIFO (named pipe)" if stat.S_ISFIFO(mode) else "a socket" if stat.S_ISSOCK(mode) \
        else "a device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else "a folder" \
        if stat.S_ISDIR(mode) else "not a regular file"
