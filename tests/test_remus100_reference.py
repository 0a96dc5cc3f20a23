"""The symbolic Remus 100 reproduces the cases computed by MSS itself (tests/data/remus100)."""

import csv

import numpy as np
import pytest

from conftest import DATA
from vrpguide import remus100

RTOL, ATOL = 1e-10, 1e-12
CASES = list(csv.DictReader(open(DATA / "remus100" / "remus100_cases.csv", newline="")))


def _case_arrays(row):
    n = 12 if row["kind"] == "euler" else 13
    x = np.array([float(row[f"x{i}"]) for i in range(1, n + 1)])
    ui = np.array([float(row[f"ui{i}"]) for i in range(1, 4)])
    current = np.array([float(row["Vc"]), float(row["betaVc"]), float(row["w_c"])])
    expected = np.array([float(row[f"xdot{i}"]) for i in range(1, n + 1)])
    return x, ui, current, expected, float(row["U"])


def test_case_file_is_complete():
    kinds = [row["kind"] for row in CASES]
    assert len(CASES) == 226
    assert kinds.count("euler") == 189 and kinds.count("quat") == 37


@pytest.fixture(scope="module")
def functions():
    return {12: remus100.xdot_function("euler"), 13: remus100.xdot_function("quaternion")}


@pytest.mark.parametrize("row", CASES, ids=[f"case{row['case_id']}-{row['kind']}" for row in CASES])
def test_reference_case(row, functions):
    x, ui, current, expected, speed = _case_arrays(row)
    xdot, U = functions[x.size](x, ui, current)
    np.testing.assert_allclose(np.array(xdot).ravel(), expected, rtol=RTOL, atol=ATOL)
    np.testing.assert_allclose(float(U), speed, rtol=RTOL, atol=ATOL)


def test_numeric_wrapper_matches_reference_case():
    x, ui, current, expected, speed = _case_arrays(CASES[0])
    xdot, U = remus100.xdot(x, ui, current)
    np.testing.assert_allclose(xdot, expected, rtol=RTOL, atol=ATOL)
    assert U == pytest.approx(speed, rel=RTOL)


def test_mass_matrix():
    expected = np.loadtxt(DATA / "remus100" / "mass_matrix.csv", delimiter=",")
    np.testing.assert_allclose(np.array(remus100.mass_matrix()), expected, rtol=RTOL, atol=ATOL)
