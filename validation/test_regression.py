"""Every model's own output against its stored reference (regression).

The fast models are deterministic (exact load balance, closed-form averages, FFTs), so a
live recomputation shall reproduce the stored numbers to rounding: rtol 1e-9 with an
absolute floor of 1e-15 m / 1e-6 N. The Boussinesq solver iterates to a relative residual
of 1e-8, so one point per case is recomputed and compared at rtol 1e-6 (absolute floor
1e-12 m: q values near a filter dip are small differences of approaches of ~40 um).
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from filters.models import names
from validation import cases, compare

FAST = names(fast=True)
CASE_NAMES = sorted(cases.CASES)


def _atol(column: str) -> float:
    return 1e-6 if column.endswith("_N") else 1e-15


@pytest.mark.parametrize("case", CASE_NAMES)
@pytest.mark.parametrize("model", FAST)
def test_fast_model_reproduces_its_stored_output(model, case, refdir):
    """A fast model's live output shall equal its stored reference to rounding (1e-9)."""
    stored, _ = cases.load(case, model, "default", directory=refdir)
    c = cases.CASES[case]
    rows = [c.compute(model, {}, k) for k in c.keys]
    for col in c.columns:
        live = np.concatenate([np.atleast_1d(np.asarray(r[col], dtype=float)) for r in rows])
        assert_allclose(
            live, stored[col], rtol=1e-9, atol=_atol(col), err_msg=f"{model} {case} {col}"
        )


@pytest.mark.parametrize("case", CASE_NAMES)
def test_boussinesq_reproduces_its_stored_output(case, refdir):
    """The Boussinesq solver shall reproduce one stored point of every case within 1e-6."""
    if not compare.available(case, "boussinesq", "fine", directory=refdir):
        pytest.fail(f"no stored Boussinesq reference for {case}")
    stored, meta = cases.load(case, "boussinesq", "fine", directory=refdir)
    c = cases.CASES[case]
    key = c.keys[len(c.keys) // 2]
    row = c.compute("boussinesq", meta["parameters"]["options"], key)
    vec = isinstance(row[c.columns[0]], list)
    i0 = c.keys.index(key) * (cases.DIPPED_CHUNK if vec else 1)
    for col in c.columns:
        live = np.atleast_1d(np.asarray(row[col], dtype=float))
        assert_allclose(
            live,
            stored[col][i0 : i0 + live.size],
            rtol=1e-6,
            atol=1e-12 if col.endswith("_m") else 1e-6,
            err_msg=f"boussinesq {case} {col}",
        )
