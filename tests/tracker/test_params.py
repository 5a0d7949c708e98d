"""Tracker parameters: a parameter several trackers share is one parameter, validated alike."""

from __future__ import annotations

import dataclasses

import pytest

import tracker
from tracker.fof import FoFParams
from tracker.guided_params import GuidedParams
from tracker.htfoa import HTFOAParams
from tracker.msepf import MSEPFParams

CLASSES = (FoFParams, HTFOAParams, MSEPFParams, GuidedParams)


def _fields(cls) -> dict[str, dataclasses.Field]:
    return {f.name: f for f in dataclasses.fields(cls)}


def _shared() -> list[tuple[str, type, type]]:
    pairs = []
    for i, a in enumerate(CLASSES):
        for b in CLASSES[i + 1:]:
            pairs += [(n, a, b) for n in sorted(set(_fields(a)) & set(_fields(b)))]
    return pairs


@pytest.mark.parametrize("name, a, b", _shared(), ids=lambda v: getattr(v, "__name__", v))
def test_a_shared_parameter_has_one_range_and_meaning(name, a, b):
    fa, fb = _fields(a)[name], _fields(b)[name]
    assert fa.metadata["range"] == fb.metadata["range"]
    assert fa.metadata["doc"] == fb.metadata["doc"]
    assert fa.type == fb.type


def test_the_guided_flock_shares_the_klt_and_particle_parameters():
    shared = set(_fields(GuidedParams))
    assert {"n_features", "lk_win", "lk_levels", "xi_col"} <= shared & set(_fields(FoFParams))
    assert {"n_particles", "motion_threshold", "likelihood_sharpness"} <= \
        shared & set(_fields(MSEPFParams))


@pytest.mark.parametrize("name", ["fof", "msepf", "guided"])
def test_a_shared_parameter_out_of_range_names_itself_and_prints_a_number(name):
    with pytest.raises(ValueError, match=r"\.lk_win must be in \[5, 101\], got 200$|"
                                         r"\.n_particles must be in \[1, 100000\], got 0$"):
        tracker.make(name, **({"n_particles": 0} if name == "msepf" else {"lk_win": 200}))
