"""Current models against literal loops and their stationary statistics."""

import math

import numpy as np
import pytest

from vrpguide.simulation import current


def test_first_order_recursion_equals_the_loop(rng):
    inputs = rng.normal(size=5000)
    factor = math.exp(-0.05 / 20.0)
    expected, y = np.empty_like(inputs), 0.7
    for k, value in enumerate(inputs):
        y = factor * y + value
        expected[k] = y
    np.testing.assert_allclose(current.first_order_recursion(factor, inputs, 0.7), expected, rtol=1e-12, atol=1e-12)


def test_mss_profile_equals_a_literal_port_of_its_loop():
    """SIMremus100.m: V_c and beta_c updated each step, then white noise added."""
    steps, h = 24000, 0.05
    series = current.MssCurrentProfile().series(steps, h, np.random.default_rng(5))
    noise = np.random.default_rng(5).standard_normal((2, steps))
    speed, direction = 0.5, math.radians(150)
    for k in range(steps):
        t = k * h
        speed = math.exp(-h * 0.05) * speed + (1 - math.exp(-h * 0.05)) * 0.65 if t > 800 else 0.5
        direction = (
            math.exp(-h * 0.1) * direction + (1 - math.exp(-h * 0.1)) * math.radians(160)
            if t > 500
            else math.radians(150)
        )
        direction += noise[1, k] / 1000
        speed += 0.002 * noise[0, k]
        assert series[k, 0] == pytest.approx(speed, abs=1e-12)
        assert series[k, 1] == pytest.approx(direction, abs=1e-12)
    assert np.all(series[:, 2] == 0.1)
    assert series[-1, 0] == pytest.approx(0.65, abs=0.02)


def test_gauss_markov_statistics():
    model = current.GaussMarkovCurrent(speed=0.5, direction=1.0, speed_std=0.05, direction_std=0.1, time_constant=10.0)
    series = model.series(400000, 0.05, np.random.default_rng(3))
    assert series[:, 0].mean() == pytest.approx(0.5, abs=0.01)
    assert series[:, 0].std() == pytest.approx(0.05, rel=0.1)
    assert series[:, 1].std() == pytest.approx(0.1, rel=0.1)
    lag = int(10.0 / 0.05)  # correlation exp(-1) after one time constant
    centred = series[:, 1] - series[:, 1].mean()
    correlation = np.mean(centred[:-lag] * centred[lag:]) / centred.var()
    assert correlation == pytest.approx(math.exp(-1), abs=0.07)
    assert np.all(series[:, 0] >= 0)


def test_constant_current_and_checks():
    np.testing.assert_array_equal(current.ConstantCurrent(0.2, 0.5, 0.1).series(3, 0.05, None), [[0.2, 0.5, 0.1]] * 3)
    with pytest.raises(ValueError, match="current speed must be a finite number >= 0"):
        current.ConstantCurrent(-0.1)
    with pytest.raises(ValueError, match="time_constant must be a finite number > 0"):
        current.GaussMarkovCurrent(time_constant=0.0)


@pytest.mark.parametrize("time_constant", [1e-6, 0.01, 0.05, 1.0])
def test_short_time_constants_stay_finite(time_constant):
    model = current.GaussMarkovCurrent(speed_std=0.05, direction_std=0.1, time_constant=time_constant)
    series = model.series(30000, 0.05, np.random.default_rng(1))
    assert np.all(np.isfinite(series))
    assert series[:, 0].std() == pytest.approx(0.05, rel=0.1)


def test_recursion_with_a_small_factor_equals_the_loop(rng):
    inputs, factor = rng.normal(size=3000), math.exp(-1.0)
    expected, y = [], 0.3
    for value in inputs:
        y = factor * y + value
        expected.append(y)
    np.testing.assert_allclose(current.first_order_recursion(factor, inputs, 0.3), expected, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(current.first_order_recursion(0.0, inputs, 5.0), inputs)


def _block_definition(factor, inputs, initial):
    """The recursion's block formula written out per block (the definition :class:`FirstOrderRecursion` vectorizes)."""
    block = current.recursion_block(factor)
    out, previous = np.empty_like(inputs), float(initial)
    for start in range(0, inputs.size, block):
        chunk = inputs[start : start + block]
        powers = factor ** np.arange(1, chunk.size + 1)
        out[start : start + chunk.size] = powers * (previous + np.cumsum(chunk / powers))
        previous = out[start + chunk.size - 1]
    return out


def _in_pieces(feed, total, rng, largest=3000):
    """``feed(start, stop)`` over ``[0, total)`` in pieces of random length."""
    start = 0
    while start < total:
        stop = min(total, start + int(rng.integers(1, largest)))
        feed(start, stop)
        start = stop


@pytest.mark.parametrize("factor", [1.0, math.exp(-0.05 / 100.0), math.exp(-0.05 * 0.05), 0.5, 1e-5])
@pytest.mark.parametrize("size", [1, 1023, 1024, 1025, 28001])
def test_the_recursion_in_pieces_is_its_block_formula_bit_for_bit(factor, size, rng):
    inputs = rng.normal(size=size)
    expected = _block_definition(factor, inputs, 0.3)
    np.testing.assert_array_equal(current.first_order_recursion(factor, inputs, 0.3), expected)
    recursion, out = current.FirstOrderRecursion(factor, 0.3, size), np.empty(size)

    def feed(start, stop):
        out[start:stop] = recursion.feed(inputs[start:stop])

    _in_pieces(feed, size, rng)
    np.testing.assert_array_equal(out, expected)


@pytest.mark.parametrize(
    "model",
    [
        current.ConstantCurrent(0.3, 1.0, 0.1),
        current.GaussMarkovCurrent(),
        current.GaussMarkovCurrent(time_constant=0.01),
        current.MssCurrentProfile(),
    ],
    ids=["constant", "gauss-markov", "gauss-markov-short", "mss"],
)
@pytest.mark.parametrize("steps", [1, 10001, 30001])
def test_a_current_stream_in_pieces_is_its_series_bit_for_bit(model, steps, rng):
    expected = model.series(steps, 0.05, np.random.default_rng(5))
    stream, out = model.stream(steps, 0.05, np.random.default_rng(5)), np.empty((steps, 3))
    _in_pieces(lambda start, stop: stream.fill(out[start:stop]), steps, rng, largest=9000)
    np.testing.assert_array_equal(out, expected)


@pytest.mark.parametrize("drawn_by", ["kernel", "numpy"])
@pytest.mark.parametrize("name", ["paper-current", "mss-remus100", "npsauv-survey"])
def test_the_inputs_of_a_run_in_pieces_are_its_whole_inputs_bit_for_bit(name, drawn_by, rng, monkeypatch):
    from vrpguide.simulation import inputs, inputs_kernel, scenario

    if drawn_by == "numpy":
        monkeypatch.setattr(inputs_kernel, "kernel", lambda: None)
    case = scenario.builtin(name).replace(duration=700.0)
    assert inputs.InputStream(case, 4).compiled == (drawn_by == "kernel")
    whole = inputs.exogenous_inputs(case, 4)
    # The whole-run order, written out: the position noise, then the attitude noise, from the noise stream.
    noise_stream, _ = (np.random.default_rng(s) for s in np.random.SeedSequence(4).spawn(2))
    for columns, std in ((slice(0, 3), case.noise.position_std), (slice(3, 6), case.noise.attitude_std)):
        expected = noise_stream.normal(0.0, std, (case.steps, 3)) if std > 0 else np.zeros((case.steps, 3))
        np.testing.assert_array_equal(whole[:, columns], expected)
    stream, out = inputs.InputStream(case, 4), np.empty_like(whole)
    _in_pieces(lambda start, stop: stream.fill(out[start:stop]), case.steps, rng, largest=5000)
    np.testing.assert_array_equal(out, whole)
    with pytest.raises(ValueError, match="steps of inputs"):
        stream.fill(np.empty((1, 9)))
