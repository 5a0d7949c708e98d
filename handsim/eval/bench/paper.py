"""The paper's reported figures (Chen, Zheng, Chen, Zhang 2014, Tables 1-2, section 4).

Transcribed from ``shared/reference/paper_results.toml``; type ids are speed (quick = 1),
posture change (1), sleeves (short = 1).
"""

from __future__ import annotations

TYPES = ("000", "001", "010", "011", "100", "101", "110", "111")
#: Table 1: sequences and frames per type (42 sequences, 24,164 frames).
SEQUENCES = dict(zip(TYPES, (7, 6, 4, 6, 5, 4, 2, 8), strict=True))
FRAMES = dict(zip(TYPES, (4959, 4756, 2862, 4066, 1933, 1692, 582, 3314), strict=True))
#: Table 2: frames tracked until the target is first lost, summed per type.
TABLE2 = {
    "msepf": dict(zip(TYPES, (981, 211, 872, 295, 164, 78, 17, 100), strict=True)),
    "fof": dict(zip(TYPES, (1898, 2607, 1453, 1552, 741, 597, 252, 1248), strict=True)),
    "htfoa": dict(zip(TYPES, (3074, 3346, 1641, 1945, 895, 624, 286, 1404), strict=True)),
}
#: Reported speed per 640x480 frame [ms] (MSEPF: 1.372 ms per particle, 100 particles).
MS_PER_FRAME = {"htfoa": 12.0, "fof": 12.0, "msepf": 137.2}
#: Figure 3: the N_nby values tried and the best.
N_NBY_TESTED, N_NBY_BEST = (5, 10, 15, 20, 25), 20
