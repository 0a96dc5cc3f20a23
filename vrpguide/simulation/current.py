"""Ocean currents as per-step series ``[V_c, beta_c, w_c]`` (m/s, rad, m/s), as MSS defines them.

``V_c`` and ``beta_c`` are the speed and direction of the horizontal current in
NED (``beta_c = pi/2`` flows along y, east); ``w_c`` is added to the BODY heave
velocity (MSS ``remus100.m``).  A current does not depend on the vehicle, so
each run draws its series from its own generator: the same seed gives the
same series, bit for bit, whatever the number of threads.  ``series(steps,
step, rng)`` draws it at once; ``stream(steps, step, rng)`` piece by piece as a
run proceeds (:class:`CurrentStream`: the same values bit for bit, in memory
that does not grow with the series' length).

Directions are in radians within ``[-2 pi, 2 pi]`` (a larger value is taken
for degrees given by mistake; a TOML scenario takes ``direction_deg``).

* :class:`ConstantCurrent`.
* :class:`GaussMarkovCurrent`: first-order Gauss-Markov processes in speed and
  direction about their means, ``x_dot = -(x - x_mean)/T + w``, discretized
  exactly, with stationary standard deviations ``speed_std``, ``direction_std``.
* :class:`MssCurrentProfile`: the profile of MSS ``SIMremus100.m`` in its 3-D
  ALOS mode: ``V_c = 0.5`` m/s, after 800 s approaching 0.65 m/s at the rate
  0.05 /s; ``beta_c = 150`` deg, after 500 s approaching 160 deg at 0.1 /s;
  each step ``beta_c += N(0, 0.001^2)`` rad and ``V_c += N(0, 0.002^2)`` m/s;
  ``w_c = 0.1`` m/s.
"""

import copy
import dataclasses
import functools
import math

import numpy as np

from vrpguide import validation

BLOCK = 1024  # samples per vectorized block of the first-order recursions


MEMORYLESS = 1e-200  # a recursion factor below this is taken as 0: factor y[k-1] is below 1e-200 of y


@functools.lru_cache(maxsize=256)
def _powers(factor, count):
    """``factor ** np.arange(1, count + 1)``, read-only (the same array for every recursion of this factor)."""
    powers = factor ** np.arange(1, count + 1)
    powers.flags.writeable = False
    return powers


def recursion_block(factor):
    """Samples per block of :class:`FirstOrderRecursion` for ``factor`` in ``[1e-200, 1]``: ``factor^-block <
    1e100``, or blocks of one sample (``factor^-1 <= 1e200``) for a factor below ``1e-100``."""
    return BLOCK if factor == 1.0 else max(1, min(BLOCK, int(100.0 / -math.log10(factor))))


class FirstOrderRecursion:
    """``y[k] = factor * y[k-1] + inputs[k]`` with ``y[-1] = initial``, fed in pieces of any length.

    Within a block of :func:`recursion_block` samples ``y[k] = factor^(k+1)
    (y[-1] + sum_j factor^-(j+1) inputs[j])``, with ``k`` and ``j`` counted
    from the block's start and ``y[-1]`` the last value of the previous block.
    The block is short enough that ``factor^-block`` stays below ``1e100`` (a
    factor below ``1e-100``: blocks of one sample), so a small ``factor`` (a
    short time constant) neither overflows nor divides by zero; ``factor = 0``
    is the memoryless ``y = inputs``, and so is a factor below
    :data:`MEMORYLESS` (its term is below ``1e-200`` of ``y``).  The blocks count from
    the first sample fed, whatever the pieces: the values are the same, bit for
    bit, however a series is cut (the cumulative sum within a block carries over
    a cut).  ``length``, the series' length when known, makes the last, shorter
    block's powers those of its own length, as for a whole series.  Each piece is
    computed for all of its blocks at once; only the blocks' last values form a
    loop (one step per block, not per sample).
    """

    def __init__(self, factor, initial, length=None):
        if not 0.0 <= factor <= 1.0:
            raise ValueError(f"factor must be in [0, 1], got {factor}")
        factor = 0.0 if factor < MEMORYLESS else factor
        self.factor = factor
        self.previous = float(initial)  # y at the end of the last complete block
        self.block = recursion_block(factor) if factor > 0.0 else 1
        self.powers = _powers(factor, self.block) if factor > 0.0 else None
        self.length = length
        self.position = 0  # samples fed
        self.offset = 0  # samples of the current block already fed
        self.carry = 0.0  # the cumulative sum of the current block so far

    def feed(self, inputs):
        """The next ``len(inputs)`` values of ``y``."""
        inputs = np.asarray(inputs, dtype=float)
        if self.factor == 0.0:
            return inputs.copy()
        out = np.empty_like(inputs)
        done = 0
        if self.offset:  # finish the block a previous piece began
            done = min(self.block - self.offset, inputs.size)
            self._partial(inputs[:done], out[:done])
        whole = (inputs.size - done) // self.block
        if whole:
            end = done + whole * self.block
            self._blocks(inputs[done:end].reshape(whole, self.block), out[done:end].reshape(whole, self.block))
            done = end
        if done < inputs.size:
            self._partial(inputs[done:], out[done:])
        return out

    def _block_powers(self):
        """``factor^(1..)`` of the current block: of its own length if it is the series' last, shorter one."""
        begin = self.position - self.offset
        if self.length is not None and begin + self.block > self.length:
            return self.last_block_powers()
        return self.powers

    def last_block_powers(self):
        """``factor^(1..)`` of the series' last block, shorter than the others (``length`` known, not a multiple
        of the block)."""
        begin = self.length - self.length % self.block
        return _powers(self.factor, self.length - begin)

    def _partial(self, inputs, out):
        """Part of one block, from ``offset``: the cumulative sum goes on from ``carry``."""
        powers = self._block_powers()[self.offset : self.offset + inputs.size]
        terms = inputs / powers
        if self.offset:
            terms[0] = self.carry + terms[0]
        sums = np.cumsum(terms)
        np.multiply(powers, self.previous + sums, out=out)
        self.offset += inputs.size
        self.position += inputs.size
        self.carry = sums[-1]
        if self.offset == self.block:
            self.previous, self.offset, self.carry = float(out[-1]), 0, 0.0

    def _blocks(self, inputs, out):
        """Whole blocks (rows), each from the last value of the one before."""
        sums = np.cumsum(inputs / self.powers, axis=1)
        last = self.powers[-1]
        starts = np.empty(inputs.shape[0])
        previous = self.previous
        for row, total in enumerate(sums[:, -1].tolist()):
            starts[row] = previous
            previous = float(last * (previous + total))
        np.multiply(self.powers, starts[:, None] + sums, out=out)
        self.previous = float(out[-1, -1])
        self.position += inputs.size


def first_order_recursion(factor, inputs, initial):
    """``y[k] = factor * y[k-1] + inputs[k]`` with ``y[-1] = initial``, vectorized in blocks.

    See :class:`FirstOrderRecursion` (the same values, for a whole series at once).
    """
    inputs = np.asarray(inputs, dtype=float)
    return FirstOrderRecursion(factor, initial, inputs.size).feed(inputs)


def skipped(generator, draws, piece=4096):
    """A copy of ``generator`` advanced past ``draws`` standard normal draws (drawn in pieces, not kept)."""
    generator = copy.deepcopy(generator)
    scratch = np.empty(min(draws, piece))
    while draws > 0:
        count = min(draws, piece)
        generator.standard_normal(out=scratch[:count])
        draws -= count
    return generator


class _Drawn:
    """Consecutive pieces of an array drawn beforehand: ``source(count)`` gives the next ``count`` values."""

    def __init__(self, values):
        self.values, self.done = values, 0

    def __call__(self, count):
        self.done += count
        return self.values[self.done - count : self.done]


def _two_rows(rng, steps, whole):
    """The sources of the rows of ``rng.standard_normal((2, steps))``: drawn at once, or piece by piece.

    Piece by piece, the second row's draws come from a copy of ``rng`` advanced past the first row's.
    """
    if whole:
        noise = rng.standard_normal((2, steps))
        return _Drawn(noise[0]), _Drawn(noise[1])
    return rng.standard_normal, skipped(rng, steps).standard_normal


class CurrentStream:
    """The series of a current piece by piece: ``fill(out)`` writes its next ``len(out)`` rows ``[V_c, beta_c, w_c]``.

    The pieces, joined, are the model's ``series(steps, step, rng)`` bit for bit (the same draws in the same
    order), so a run can draw its current as it goes, in memory that does not grow with its time limit.
    """

    def fill(self, out):
        raise NotImplementedError


class _ConstantStream(CurrentStream):
    def __init__(self, row):
        self.row = np.array(row, dtype=float)

    def fill(self, out):
        out[:] = self.row


class _GaussMarkovStream(CurrentStream):
    def __init__(self, model, steps, step, sources):
        factor = math.exp(-step / model.time_constant)
        gain = math.sqrt(1 - factor**2)
        self.model = model
        self.scales = (model.speed_std * gain, model.direction_std * gain)
        self.sources = sources
        self.recursions = (FirstOrderRecursion(factor, 0.0, steps), FirstOrderRecursion(factor, 0.0, steps))

    def fill(self, out):
        count = out.shape[0]
        speed, direction = (
            recursion.feed(scale * source(count))
            for recursion, scale, source in zip(self.recursions, self.scales, self.sources)
        )
        np.maximum(self.model.speed + speed, 0.0, out=out[:, 0])
        out[:, 1] = self.model.direction + direction
        out[:, 2] = self.model.vertical


class _MssProfileStream(CurrentStream):
    def __init__(self, model, steps, step, sources):
        self.sources = sources
        self.parts = mss_profile_parts(model, step, steps)
        self.vertical = model.vertical
        self.done = 0

    def fill(self, out):
        count = out.shape[0]
        self.parts[0].fill(self.done, 0.002 * self.sources[0](count), out[:, 0])
        self.parts[1].fill(self.done, self.sources[1](count) / 1000.0, out[:, 1])
        out[:, 2] = self.vertical
        self.done += count


class _ProfilePart:
    """One channel of the MSS profile: ``initial`` plus noise up to ``onset``, then ``a x + (1 - a) target``."""

    def __init__(self, initial, target, onset, rate, step, steps):
        self.initial = initial
        # The first step k with k h > onset, as np.arange(steps) * step > onset finds it (steps if none).
        first = min(max(int(onset // step), 0), steps)
        while first > 0 and (first - 1) * step > onset:
            first -= 1
        while first < steps and not first * step > onset:
            first += 1
        self.first, self.steps = first, steps
        self.a = math.exp(-step * rate)
        self.constant = (1 - self.a) * target
        self.recursion = None
        self.last = initial  # the value before the recursion's first step

    def fill(self, start, noise, out):
        before = min(max(self.first - start, 0), noise.size)
        np.add(self.initial, noise[:before], out=out[:before])
        if before:
            self.last = float(out[before - 1])
        if before < noise.size:
            if self.recursion is None:
                self.recursion = FirstOrderRecursion(self.a, self.last, self.steps - self.first)
            out[before:] = self.recursion.feed(self.constant + noise[before:])


def mss_profile_parts(model, step, steps):
    """The speed and direction channels of an :class:`MssCurrentProfile` over ``steps`` periods of ``step`` s."""
    return (
        _ProfilePart(model.speed, model.speed_growth * model.speed, 800.0, 0.05, step, steps),
        _ProfilePart(model.direction, model.direction + model.direction_turn, 500.0, 0.1, step, steps),
    )


def _whole(stream, steps):
    out = np.empty((steps, 3))
    stream.fill(out)
    return out


@dataclasses.dataclass(frozen=True)
class ConstantCurrent:
    """A constant current: speed (m/s, >= 0), direction (rad, NED), vertical ``w_c`` (m/s)."""

    speed: float = 0.0
    direction: float = 0.0
    vertical: float = 0.0

    def __post_init__(self):
        validation.scalar(self.speed, "current speed", low=0.0, unit="m/s")
        validation.angle(self.direction, "current direction")
        validation.scalar(self.vertical, "current vertical", unit="m/s")

    def series(self, steps, step, rng):
        """``(steps, 3)`` array of ``[V_c, beta_c, w_c]``."""
        return np.tile([self.speed, self.direction, self.vertical], (steps, 1)).astype(float)

    def stream(self, steps, step, rng):
        """The series piece by piece (a :class:`CurrentStream`)."""
        return _ConstantStream([self.speed, self.direction, self.vertical])


@dataclasses.dataclass(frozen=True)
class GaussMarkovCurrent:
    """First-order Gauss-Markov speed and direction about their means (see the module docstring).

    ``speed_std`` (m/s) and ``direction_std`` (rad) are the stationary standard
    deviations, ``time_constant`` (s) the correlation time; the series starts
    at the means; the speed is kept non-negative.
    """

    speed: float = 0.5
    direction: float = math.pi / 2
    vertical: float = 0.0
    speed_std: float = 0.05
    direction_std: float = math.radians(5.0)
    time_constant: float = 100.0

    def __post_init__(self):
        validation.scalar(self.speed, "current speed", low=0.0, unit="m/s")
        validation.angle(self.direction, "current direction")
        validation.scalar(self.vertical, "current vertical", unit="m/s")
        validation.scalar(self.speed_std, "current speed_std", low=0.0, unit="m/s")
        validation.scalar(self.direction_std, "current direction_std", low=0.0, high=2 * math.pi, unit="rad")
        validation.scalar(self.time_constant, "current time_constant", low=0.0, low_open=True, unit="s")

    def series(self, steps, step, rng):
        """``(steps, 3)`` array of ``[V_c, beta_c, w_c]``, driven by ``rng.standard_normal((2, steps))``."""
        return _whole(_GaussMarkovStream(self, steps, step, _two_rows(rng, steps, whole=True)), steps)

    def stream(self, steps, step, rng):
        """:meth:`series` piece by piece (a :class:`CurrentStream`)."""
        return _GaussMarkovStream(self, steps, step, _two_rows(rng, steps, whole=False))


@dataclasses.dataclass(frozen=True)
class MssCurrentProfile:
    """The current of MSS ``SIMremus100.m`` (3-D ALOS mode); see the module docstring.

    The fields carry MSS's values; changing them scales the profile: the
    speed ``speed`` (m/s) until 800 s, then approaching ``speed_growth *
    speed``; the direction ``direction`` (rad) until 500 s, then approaching
    ``direction + direction_turn``; the vertical current ``vertical`` (m/s).
    """

    speed: float = 0.5
    direction: float = math.radians(150.0)
    vertical: float = 0.1
    speed_growth: float = 1.3  # 0.65 / 0.5
    direction_turn: float = math.radians(10.0)

    def __post_init__(self):
        validation.scalar(self.speed, "current speed", low=0.0, unit="m/s")
        validation.scalar(self.direction, "current direction", unit="rad")
        validation.scalar(self.vertical, "current vertical", unit="m/s")
        validation.scalar(self.speed_growth, "current speed_growth", low=0.0)
        validation.scalar(self.direction_turn, "current direction_turn", unit="rad")

    def series(self, steps, step, rng):
        """``(steps, 3)`` array of ``[V_c, beta_c, w_c]``, driven by ``rng.standard_normal((2, steps))``."""
        return _whole(_MssProfileStream(self, steps, step, _two_rows(rng, steps, whole=True)), steps)

    def stream(self, steps, step, rng):
        """:meth:`series` piece by piece (a :class:`CurrentStream`)."""
        return _MssProfileStream(self, steps, step, _two_rows(rng, steps, whole=False))
