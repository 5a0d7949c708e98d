"""Compiled kernels (numba) for the trackers' per-pixel work, loaded on a tracker's ``init``.

One compiled pass over a region replaces a chain of OpenCV calls and numpy temporaries where
their per-call cost and memory traffic dominate. Every kernel gives bit for bit what the chain it
replaces gives (each is tested against it), is compiled once and cached on disk
(``cache=True``), and uses no ``fastmath`` or parallel reductions, so results do not depend on
the process or on the compile cache. ``import tracker`` works without numba; a tracker that needs
a kernel raises :class:`KernelsUnavailable` from ``init``.
"""

from __future__ import annotations

import importlib
from types import ModuleType

#: What to install where numba is missing.
INSTALL = "pip install 'numba>=0.60'"


class KernelsUnavailable(ImportError):
    """numba, which compiles the trackers' kernels, cannot be imported."""


def load(name: str) -> ModuleType:
    """The kernel module ``tracker.kernels.<name>``, compiling its kernels on first use.

    Raises :class:`KernelsUnavailable` (one line: what to install) where numba is missing.
    """
    try:
        import numba  # noqa: F401
    except ImportError as exc:
        raise KernelsUnavailable(f"the trackers' compiled kernels need numba ({exc}); "
                                 f"install it: {INSTALL}") from None
    return importlib.import_module(f"{__name__}.{name}")
