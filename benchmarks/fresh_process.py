"""The cost of a fresh process's first call, imports and kernel compilation included.

    from fresh_process import first_call_seconds
    cold, warm = first_call_seconds(CODE)

``CODE`` runs in a new interpreter, twice, with numba's compile cache in a new empty folder
(cold: every kernel compiled) and then in that same folder (warm: every kernel loaded from it).
Each figure is the wall time from before the first import to the end of ``CODE``, measured in
the child.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile

_TIMED = """
import time
_start = time.perf_counter()
{code}
import json
print(json.dumps(time.perf_counter() - _start))
"""


def first_call_seconds(code: str) -> tuple[float, float]:
    """(cold, warm) seconds of ``code`` in a fresh interpreter (see the module docstring)."""
    with tempfile.TemporaryDirectory(prefix="numba-cache-") as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        return tuple(_run(code, env) for _ in ("cold", "warm"))


def _run(code: str, env: dict) -> float:
    done = subprocess.run([sys.executable, "-c", _TIMED.format(code=code)], env=env,
                          capture_output=True, text=True, check=True)
    return float(json.loads(done.stdout.strip().splitlines()[-1]))
