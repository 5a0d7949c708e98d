"""Trackers by name: the built-in ones, installed plugins, and import paths.

Three ways to name a tracker, in this order of precedence:

- a built-in name (``htfoa``, ``fof``, ``msepf``, ``camshift``, the OpenCV adapters);
- a name an installed package registers in the ``handtrack.trackers`` entry-point group
  (``[project.entry-points."handtrack.trackers"] mytracker = "mypkg.mymod:MyTracker"``); a
  plugin that reuses a built-in name is ignored with a warning;
- an import path ``module:attribute`` (``mypkg.mymod:MyTracker``), for code not installed as a
  plugin (the module must be importable: installed, or on ``sys.path``).

The attribute is a class or factory called with the tracker's parameters as keyword
arguments; what it returns must follow :class:`tracker.api.TrackerProtocol`.
"""

from __future__ import annotations

import importlib
import warnings
from collections.abc import Callable
from importlib import metadata
from typing import Any

from tracker import opencv
from tracker.api import ProtocolError, Tracker, Wrapped
from tracker.camshift import CamShift, CamShiftParams
from tracker.fof import FoF, FoFParams
from tracker.guided import Guided
from tracker.guided_params import GuidedParams
from tracker.htfoa import HTFOA, HTFOAParams
from tracker.msepf import MSEPF, MSEPFParams
from tracker.params import build

ENTRY_POINT_GROUP = "handtrack.trackers"
BUILTIN = {
    "guided": (Guided, GuidedParams),
    "htfoa": (HTFOA, HTFOAParams),
    "fof": (FoF, FoFParams),
    "msepf": (MSEPF, MSEPFParams),
    "camshift": (CamShift, CamShiftParams),
}
#: The paper's trackers.
PUBLISHED = ("htfoa", "fof", "msepf", "camshift")
#: The project's own tracker: the default of ``handtrack track`` and ``score``.
DEFAULT = "guided"
#: What ``handtrack bench`` and ``stress`` run unless told otherwise: ours, then the paper's.
BENCH = (DEFAULT, *PUBLISHED)


def _plugins() -> dict[str, metadata.EntryPoint]:
    found = {}
    for ep in metadata.entry_points(group=ENTRY_POINT_GROUP):
        if is_builtin(ep.name):
            warnings.warn(f"the {ENTRY_POINT_GROUP} plugin {ep.name!r} ({ep.value}) has a "
                          "built-in tracker's name and is ignored; register it under another "
                          "name", stacklevel=3)
            continue
        found.setdefault(ep.name, ep)
    return found


def is_builtin(name: str) -> bool:
    """One of this package's trackers (the published four, OpenCV's adapters): a failure of
    one is a bug here, not a user's tracker misbehaving."""
    return name in BUILTIN or name in opencv.ADAPTERS


def names() -> list[str]:
    """Every tracker :func:`make` knows by name: built-in, OpenCV's available here, plugins."""
    return [*BUILTIN, *opencv.available(), *sorted(_plugins())]


def is_import_path(name: str) -> bool:
    return ":" in name


def _load(path: str) -> Callable[..., Any]:
    module, _, attr = path.partition(":")
    try:
        obj: Any = importlib.import_module(module)
    except ImportError as exc:
        raise ProtocolError(f"tracker {path}: cannot import module {module!r} ({exc})") from None
    except Exception as exc:  # the user's module failed while importing
        raise ProtocolError(f"tracker {path}: importing {module!r} raised "
                            f"{type(exc).__name__}: {exc}") from None
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise ProtocolError(f"tracker {path}: module {module!r} has no {attr!r}")
        obj = getattr(obj, part)
    if not callable(obj):
        raise ProtocolError(f"tracker {path}: {attr!r} is not a class or function")
    return obj


def make(name: str, **params: Any) -> Tracker:
    """A tracker by name or import path, its parameters checked.

    Raises ``ValueError`` (``ProtocolError`` for a user's tracker) in one line naming the
    tracker and what is wrong.
    """
    if name in BUILTIN:
        cls, params_cls = BUILTIN[name]
        return cls(build(params_cls, params))
    if name in opencv.ADAPTERS:
        return opencv.make(name, **params)
    plugins = _plugins()
    if name in plugins:
        factory, label = _load(plugins[name].value), name
    elif is_import_path(name):
        factory, label = _load(name), name
    else:
        raise ValueError(f"unknown tracker {name!r}; choose one of {', '.join(names())}, or give "
                         "an import path such as mypkg.mymod:MyTracker")
    try:
        inner = factory(**params)
    except TypeError as exc:
        raise ProtocolError(f"tracker {label}: cannot be made with parameters {params}: "
                            f"{exc}") from None
    except Exception as exc:
        raise ProtocolError(f"tracker {label}: its constructor raised {type(exc).__name__}: "
                            f"{exc}") from None
    return inner if isinstance(inner, Tracker) else Wrapped(inner, label)
