"""results.json's values: :func:`aerovib.results.jsonable` on numeric arrays.

The rule is the JSON file format's (RFC 8259 has no inf or nan): a finite float is itself, an
infinite or nan one is null, a complex number is [real, imaginary], a bool and an integer are
themselves, an array is the nested list of its elements. The reference below applies it one
element at a time; ``jsonable`` converts a whole array at once.
"""

import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from aerovib.results import BIG_ARRAY, jsonable


def element_by_element(x):
    if isinstance(x, np.ndarray):
        return element_by_element(x.tolist())
    if isinstance(x, list):
        return [element_by_element(v) for v in x]
    if isinstance(x, bool | int):
        return x
    if isinstance(x, complex):
        return [element_by_element(x.real), element_by_element(x.imag)]
    return x if math.isfinite(x) else None


def same(a, b):
    """Equal, with the same types and the sign of zero: json.dumps tells them all apart."""
    return json.dumps(a) == json.dumps(b) and type(a) is type(b)


@given(
    hnp.arrays(
        dtype=st.sampled_from([np.float64, np.float32, np.complex128, np.int64, np.uint8, bool]),
        shape=hnp.array_shapes(min_dims=0, max_dims=3, max_side=4),
    )
)
def test_an_array_is_its_elements_one_by_one(array):
    assert same(jsonable(array), element_by_element(array))


def test_inf_nan_and_minus_zero():
    a = np.array([[1.5, np.nan], [-0.0, -np.inf]])
    assert jsonable(a) == [[1.5, None], [-0.0, None]]
    assert math.copysign(1.0, jsonable(a)[1][0]) == -1.0
    assert all(type(v) is float for v in jsonable(np.array([0.1, 2.0])))
    assert jsonable(np.array(np.nan)) is None and jsonable(np.array(2.0)) == 2.0
    assert jsonable(np.array([1 + 2j, complex(3, np.inf)])) == [[1.0, 2.0], [3.0, None]]


def test_big_arrays_still_go_to_the_npz():
    arrays = {}
    big = np.linspace(0.0, 1.0, BIG_ARRAY + 1)
    out = jsonable({"a": {"b": big, "c": np.array([np.inf])}}, arrays=arrays)
    assert out == {"a": {"b": {"npz": "arrays.npz", "name": "a.b", "shape": [big.size]},
                         "c": [None]}}  # fmt: skip
    assert arrays["a.b"] is big


@pytest.mark.parametrize("dtype", [np.float16, np.int8, np.uint64])
def test_other_numeric_types(dtype):
    a = np.arange(3).astype(dtype)
    assert same(jsonable(a), element_by_element(a))
