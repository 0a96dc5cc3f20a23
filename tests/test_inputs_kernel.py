"""The compiled inputs kernel against the NumPy definition of the inputs, bit for bit; its self-check failing."""

import ctypes
import dataclasses
import math

import numpy as np
import pytest

from vrpguide.loop import closed_loop
from vrpguide.simulation import current, inputs, inputs_kernel, scenario

WIDTH = closed_loop.INPUT_LAYOUT.size
MODELS = {
    "constant": current.ConstantCurrent(0.3, 1.0, 0.1),
    "gauss-markov": current.GaussMarkovCurrent(),
    "gauss-markov-short": current.GaussMarkovCurrent(time_constant=0.01),
    "gauss-markov-memoryless": current.GaussMarkovCurrent(time_constant=1e-5),  # factor exp(-5000) = 0
    "gauss-markov-subnormal": current.GaussMarkovCurrent(time_constant=0.05 / 740),  # factor 4e-322: memoryless
    "mss": current.MssCurrentProfile(),
}


@pytest.fixture(scope="module")
def kernel():
    handle = inputs_kernel.kernel()
    assert handle is not None, "the inputs kernel must build and agree with NumPy where a C compiler exists"
    return handle


def _numpy(noise, model, steps, step, seed):
    stream = inputs.InputStream.of(noise, model, steps, step, seed)
    assert not stream.compiled
    return stream.fill(np.empty((steps, WIDTH)))


def _pieces(stream, out, rng, largest):
    start = 0
    while start < out.shape[0]:
        stop = min(out.shape[0], start + int(rng.integers(1, largest)))
        stream.fill(out[start:stop])
        start = stop
    return out


@pytest.mark.parametrize("model", MODELS.values(), ids=MODELS.keys())
@pytest.mark.parametrize("noise", [(0.0, 0.0), (0.1, 0.0), (0.0, 0.01), (0.1, 0.01)], ids=str)
@pytest.mark.parametrize("steps", [1, 1025, 30001])
def test_the_kernel_draws_numpys_inputs_bit_for_bit_in_any_pieces(kernel, model, noise, steps, rng):
    expected = _numpy(noise, model, steps, 0.05, seed=7)
    stream = inputs.InputStream.of(noise, model, steps, 0.05, seed=7, kernel=kernel)
    assert stream.compiled
    got = _pieces(stream, np.full((steps, WIDTH), np.nan), rng, largest=7000)
    np.testing.assert_array_equal(got, expected)
    with pytest.raises(ValueError, match="steps of inputs"):
        stream.fill(np.empty((1, WIDTH)))


@pytest.mark.parametrize("name", ["paper-current", "paper-ideal", "mss-remus100", "npsauv-survey", "helix-descent"])
def test_runs_draw_their_inputs_in_the_kernel_and_equal_numpy(kernel, name):
    case = scenario.builtin(name).replace(duration=900.0)
    stream = inputs.InputStream(case, 3)
    assert stream.compiled
    got = stream.fill(np.empty((case.steps, WIDTH)))
    noise = (case.noise.position_std, case.noise.attitude_std)
    np.testing.assert_array_equal(got, _numpy(noise, case.current, case.steps, case.settings.step, 3))


def test_rows_the_kernel_cannot_write_in_place_get_the_same_values(kernel):
    model, noise = MODELS["mss"], (0.1, 0.01)
    expected = _numpy(noise, model, 600, 0.05, seed=2)
    stream = inputs.InputStream.of(noise, model, 600, 0.05, seed=2, kernel=kernel)
    fortran = np.asfortranarray(np.empty((300, WIDTH)))
    stream.fill(fortran)
    wide = np.empty((300, 2 * WIDTH))
    stream.fill(wide[:, ::2])  # a column stride of two entries
    np.testing.assert_array_equal(np.vstack([fortran, wide[:, ::2]]), expected)
    with pytest.raises(ValueError, match=r"float64 \(n, 9\) array, got float64 \(1, 4\)"):
        stream.fill(np.empty((1, 4)))
    with pytest.raises(ValueError, match=r"float64 \(n, 9\) array, got float32"):
        stream.fill(np.empty((1, WIDTH), dtype=np.float32))


def test_a_current_model_the_kernel_does_not_know_is_drawn_in_numpy(kernel):
    @dataclasses.dataclass(frozen=True)
    class Doubled(current.ConstantCurrent):  # only a series: drawn at once in NumPy
        stream = None

        def series(self, steps, step, rng):
            return 2.0 * super().series(steps, step, rng)

    stream = inputs.InputStream.of((0.1, 0.0), Doubled(0.2, 0.5, 0.1), 40, 0.05, seed=1, kernel=kernel)
    assert not stream.compiled
    out = stream.fill(np.empty((40, WIDTH)))
    np.testing.assert_array_equal(out[:, 6:], [[0.4, 1.0, 0.2]] * 40)


@pytest.mark.parametrize(
    "broken",
    [
        ("/ 1000.0;", "/ 1000.5;"),  # the MSS direction noise scaled wrongly
        ("r->offset == r->block", "r->offset == r->block - 1"),  # recursion blocks one sample short
        ("(speed > 0.0 || speed != speed) ? speed : 0.0", "speed"),  # the speed no longer kept non-negative
        ("drop_skipped(s, &s->current[1]);", ""),  # the current's second channel not advanced
    ],
    ids=["direction-scale", "block-length", "negative-speed", "no-skip"],
)
def test_the_self_check_refuses_a_kernel_that_differs_from_numpy(kernel, broken):
    from vrpguide.native import compiled

    old, new = broken
    assert old in inputs_kernel.SOURCE
    library = compiled.build_and_load({"vrpguide_inputs_kernel.c": inputs_kernel.SOURCE.replace(old, new)}, [])
    handle = library._cdll
    handle.vrpguide_inputs_fill.restype = ctypes.c_longlong
    handle.vrpguide_inputs_fill.argtypes = inputs_kernel.FILL_ARGUMENTS
    assert inputs_kernel._agrees_with_numpy(handle, kernel[1]) is False
    assert inputs_kernel._agrees_with_numpy(kernel[0], kernel[1]) is True


def test_a_recursion_factor_too_small_to_invert_is_memoryless_and_finite():
    inputs = np.random.default_rng(2).normal(size=3000)
    for factor in (math.exp(-740.0), 1e-250):  # subnormal, and normal but its inverse beyond 1e200
        np.testing.assert_array_equal(current.first_order_recursion(factor, inputs, 0.3), inputs)
    series = current.GaussMarkovCurrent(time_constant=0.05 / 740).series(3000, 0.05, np.random.default_rng(1))
    assert np.all(np.isfinite(series))


@pytest.mark.parametrize("drawn_by", ["kernel", "numpy"])
def test_a_fill_says_whether_its_rows_are_finite(kernel, drawn_by):
    handle = kernel if drawn_by == "kernel" else None
    model = MODELS["gauss-markov"]
    calm = inputs.InputStream.of((0.1, 0.01), model, 50, 0.05, seed=1, kernel=handle)
    calm.fill(np.empty((50, WIDTH)))
    assert calm.finite
    wild = inputs.InputStream.of((1e308, 0.0), model, 50, 0.05, seed=1, kernel=handle)  # std * z overflows
    out = wild.fill(np.empty((50, WIDTH)))
    assert not np.isfinite(out).all() and not wild.finite
