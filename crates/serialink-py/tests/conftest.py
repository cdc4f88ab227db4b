"""Shared helpers: the workspace's reference data and the reference measure."""

import json
import pathlib

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
REFERENCE = ROOT / "tests" / "data" / "reference"
URDF = ROOT / "tests" / "data" / "urdf"
TOL = 1e-10


def rel_err(got, want):
    """max|got - want| / (1 + max|want|), the reference data's measure (inf on a shape mismatch)."""
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    if got.shape != want.shape:
        return np.inf
    return float(np.max(np.abs(got - want)) / (1.0 + np.max(np.abs(want)))) if want.size else 0.0


def reference_files():
    return sorted(REFERENCE.glob("*.json"))


def urdf_files():
    return sorted(p for p in URDF.glob("*.json"))


def load_json(path):
    return json.loads(pathlib.Path(path).read_text())


def stack(cases, key):
    return np.array([c[key] for c in cases], dtype=float)


@pytest.fixture(params=reference_files(), ids=lambda p: p.stem)
def reference(request):
    """(robot, cases) of one reference file."""
    import serialink as sl

    path = request.param
    return sl.Robot.load(str(path)), load_json(path)["cases"], path
