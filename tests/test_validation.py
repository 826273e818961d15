"""The boundary checks of bilateral/validation.py: a numeric array skips the scan for None and
text and gives the same result as the same values as a list; the symmetry check of
``as_matrix3`` is ``np.allclose(m, m.T, rtol=1e-12, atol=1e-12 max(1, max|m|))`` written out."""

import numpy as np
import pytest

from bilateral.errors import ParameterError, ParameterTypeError
from bilateral.validation import as_array, as_matrix3


@pytest.mark.parametrize("values", [[1, 2, 3], [1.5, -2.0, 3.25], [True, False, True]])
def test_numeric_arrays_give_what_their_lists_give(values):
    for dtype in (None, float, int, bool):
        arr = np.asarray(values, dtype=dtype)
        got = as_array("k", arr, (3,))
        assert got.dtype == np.float64
        np.testing.assert_array_equal(got, as_array("k", arr.tolist(), (3,)))
        assert got is not arr   # a copy: the caller's array is never aliased


def test_lists_with_text_or_none_are_still_refused():
    with pytest.raises(ParameterTypeError, match=r"k: expected numbers of shape \(3,\)"):
        as_array("k", [1.0, None, 2.0], (3,))
    with pytest.raises(ParameterTypeError, match=r"k: expected numbers of shape \(3,\)"):
        as_array("k", np.array([1.0, "a", 2.0], dtype=object), (3,))
    with pytest.raises(ParameterError, match="k: expected finite values"):
        as_array("k", np.array([1.0, np.nan, 2.0]), (3,))


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e6])
@pytest.mark.parametrize("skew", [0.0, 0.4e-12, 0.9e-12, 1.1e-12, 3e-12, 1e-9])
def test_symmetry_check_agrees_with_allclose(scale, skew):
    base = scale * np.array([[2.0, 0.3, 0.1], [0.3, 1.5, 0.2], [0.1, 0.2, 1.0]])
    m = base.copy()
    m[0, 1] += skew * scale * 2.0   # relative asymmetry of about skew
    expected = np.allclose(m, m.T, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(m).max()))
    if expected:
        out = as_matrix3("K", m, spd=True)
        np.testing.assert_array_equal(out, 0.5 * (m + m.T))
    else:
        with pytest.raises(ParameterError, match="K: expected a symmetric matrix"):
            as_matrix3("K", m, spd=True)
