"""The per-step inputs of a run (:mod:`vrpguide.simulation.inputs`) drawn in compiled code, bit for bit the same.

A batch draws the inputs of every run; in NumPy their pieces held the GIL for
about 7% of a run's time (small arrays, a Python loop over each
recursion's blocks, the drawn-and-dropped draws that position a source), so
threads stopped scaling.  This C kernel fills the input rows of a run with the
GIL released (a ctypes call), with the same values:

* the normal draws are NumPy's own: the kernel calls ``random_normal`` and
  ``random_standard_normal``, the functions behind ``Generator.normal`` and
  ``Generator.standard_normal``, exported by ``numpy.random._generator``, on
  each generator's ``bitgen_t`` (the generator objects stay in Python and are
  used by no one else meanwhile);
* each source that the whole-run order puts after another (the attitude noise
  after every position draw, the current's second channel after its first) is
  a copy of its generator whose first draws the kernel drops at its first fill,
  as :func:`vrpguide.simulation.current.skipped` does;
* the current models' first-order recursions follow the block formula of
  :class:`vrpguide.simulation.current.FirstOrderRecursion` operation by
  operation (the cumulative sum within a block is sequential in NumPy too);
  their powers ``factor^(1..)`` are NumPy's, computed in Python and handed over.

Only the three current models of :mod:`vrpguide.simulation.current` are known
to the kernel; another model is drawn in NumPy.  :func:`kernel` builds the
kernel on first use (in the library of :mod:`vrpguide.native.run_kernels`)
and checks it against NumPy on short streams of every model before it is
used; it returns None where no compiler works, where NumPy does not export its
draws, or where the check fails: the inputs are then drawn in NumPy.
"""

import ctypes
import math

import numpy as np

from vrpguide.loop import closed_loop
from vrpguide.simulation import current

CONSTANT, GAUSS_MARKOV, MSS_PROFILE = 0, 1, 2  # the current models the kernel knows
KINDS = {
    current.ConstantCurrent: CONSTANT,
    current.GaussMarkovCurrent: GAUSS_MARKOV,
    current.MssCurrentProfile: MSS_PROFILE,
}

SOURCE = r"""/* vrpguide inputs kernel: the measurement noise and the current of a run (vrpguide.simulation.inputs).
 * Generated from vrpguide/simulation/inputs_kernel.py; the normal draws are NumPy's own functions. */
#include <math.h>
#include <stddef.h>

#if defined(__GNUC__)
#define EXPORT __attribute__((visibility("default")))
#else
#define EXPORT
#endif

typedef long long i64;
typedef double (*normal_fn)(void *bitgen, double loc, double scale); /* numpy random_normal */
typedef double (*standard_fn)(void *bitgen);                       /* numpy random_standard_normal */

typedef struct {
  void *bitgen; /* the bitgen_t of the source's numpy generator */
  i64 skip;     /* standard normal draws still to drop before its first value */
} source;

/* y[k] = factor^(k+1) (y[-1] + sum_j factor^-(j+1) u[j]) within blocks of `block` samples (current.py). */
typedef struct {
  double factor, previous, carry;
  i64 offset, position, block, length;
  const double *powers;      /* factor^(1..block) */
  const double *last_powers; /* factor^(1..length % block) of the last, shorter block, or NULL */
} recursion;

/* One channel of the MSS profile: initial + noise before step `first`, then the recursion. */
typedef struct {
  double initial, constant, last;
  i64 first;
  recursion rec;
} profile_part;

typedef struct {
  normal_fn normal;
  standard_fn standard_normal;
  i64 noise_fields, noise_column[2];
  double noise_std[2];
  source noise[2];
  i64 silent_fields, silent_column[2];
  i64 current_column, current_kind; /* 0 constant, 1 Gauss-Markov, 2 MSS profile */
  double row[3];   /* constant [V_c, beta_c, w_c]; Gauss-Markov means [V, beta, w]; MSS [_, _, w_c] */
  double scale[2]; /* Gauss-Markov: the driving noise's scales of speed and direction */
  source current[2];
  recursion gauss_markov[2];
  profile_part part[2];
  i64 width, done; /* entries of a row; rows written */
} stream;

static void drop_skipped(const stream *s, source *from) {
  for (; from->skip > 0; from->skip--) s->standard_normal(from->bitgen);
}

static double feed(recursion *r, double input) {
  if (r->factor == 0.0) return input;
  const i64 begin = r->position - r->offset;
  const double *powers = (r->last_powers != NULL && begin + r->block > r->length) ? r->last_powers : r->powers;
  const double power = powers[r->offset];
  const double term = input / power;
  const double sum = r->offset ? r->carry + term : term;
  const double shifted = r->previous + sum;
  const double value = power * shifted;
  r->carry = sum;
  r->offset++;
  r->position++;
  if (r->offset == r->block) {
    r->previous = value;
    r->offset = 0;
    r->carry = 0.0;
  }
  return value;
}

static double profile(profile_part *part, i64 step, double noise) {
  if (step < part->first) {
    part->last = part->initial + noise;
    return part->last;
  }
  if (step == part->first) part->rec.previous = part->last;
  const double input = part->constant + noise;
  return feed(&part->rec, input);
}

static void fill_current(stream *s, i64 step, double *out) {
  if (s->current_kind == 0) {
    out[0] = s->row[0];
    out[1] = s->row[1];
    out[2] = s->row[2];
  } else if (s->current_kind == 1) {
    const double speed_input = s->scale[0] * s->standard_normal(s->current[0].bitgen);
    const double direction_input = s->scale[1] * s->standard_normal(s->current[1].bitgen);
    const double speed = s->row[0] + feed(&s->gauss_markov[0], speed_input);
    const double direction = feed(&s->gauss_markov[1], direction_input);
    out[0] = (speed > 0.0 || speed != speed) ? speed : 0.0; /* np.maximum(speed, 0.0): NaN kept, -0.0 -> 0.0 */
    out[1] = s->row[1] + direction;
    out[2] = s->row[2];
  } else {
    const double speed_noise = 0.002 * s->standard_normal(s->current[0].bitgen);
    const double direction_noise = s->standard_normal(s->current[1].bitgen) / 1000.0;
    out[0] = profile(&s->part[0], step, speed_noise);
    out[1] = profile(&s->part[1], step, direction_noise);
    out[2] = s->row[2];
  }
}

/* The next `rows` rows of the run's inputs into out (row stride `stride` doubles); returns how many of the
 * values written are not finite (0: all finite). */
EXPORT i64 vrpguide_inputs_fill(stream *s, double *out, i64 rows, i64 stride) {
  i64 bad = 0;
  for (i64 f = 0; f < s->noise_fields; f++) drop_skipped(s, &s->noise[f]);
  if (s->current_kind != 0) {
    drop_skipped(s, &s->current[0]);
    drop_skipped(s, &s->current[1]);
  }
  for (i64 r = 0; r < rows; r++) {
    double *row = out + r * stride;
    for (i64 f = 0; f < s->silent_fields; f++)
      for (int j = 0; j < 3; j++) row[s->silent_column[f] + j] = 0.0;
    for (i64 f = 0; f < s->noise_fields; f++)
      for (int j = 0; j < 3; j++) row[s->noise_column[f] + j] = s->normal(s->noise[f].bitgen, 0.0, s->noise_std[f]);
    fill_current(s, s->done + r, row + s->current_column);
    for (i64 j = 0; j < s->width; j++) bad += !isfinite(row[j]);
  }
  s->done += rows;
  return bad;
}
"""

_I64, _DOUBLE, _POINTER = ctypes.c_longlong, ctypes.c_double, ctypes.c_void_p


class _Source(ctypes.Structure):
    _fields_ = [("bitgen", _POINTER), ("skip", _I64)]


class _Recursion(ctypes.Structure):
    _fields_ = [
        ("factor", _DOUBLE), ("previous", _DOUBLE), ("carry", _DOUBLE),
        ("offset", _I64), ("position", _I64), ("block", _I64), ("length", _I64),
        ("powers", _POINTER), ("last_powers", _POINTER),
    ]  # fmt: skip


class _ProfilePart(ctypes.Structure):
    _fields_ = [("initial", _DOUBLE), ("constant", _DOUBLE), ("last", _DOUBLE), ("first", _I64), ("rec", _Recursion)]


class _Stream(ctypes.Structure):
    _fields_ = [
        ("normal", _POINTER), ("standard_normal", _POINTER),
        ("noise_fields", _I64), ("noise_column", _I64 * 2), ("noise_std", _DOUBLE * 2), ("noise", _Source * 2),
        ("silent_fields", _I64), ("silent_column", _I64 * 2),
        ("current_column", _I64), ("current_kind", _I64),
        ("row", _DOUBLE * 3), ("scale", _DOUBLE * 2), ("current", _Source * 2),
        ("gauss_markov", _Recursion * 2), ("part", _ProfilePart * 2),
        ("width", _I64), ("done", _I64),
    ]  # fmt: skip


def _numpy_draws():
    """The addresses of NumPy's ``random_normal`` and ``random_standard_normal``, or None where not exported."""
    import numpy.random._generator as generator_module

    try:
        library = ctypes.CDLL(generator_module.__file__)
        names = ("random_normal", "random_standard_normal")
        return tuple(ctypes.cast(getattr(library, name), _POINTER).value for name in names)
    except (OSError, AttributeError):
        return None


class CompiledStream:
    """The state of one run's inputs in the kernel: ``fill(out)`` writes the next rows (GIL released).

    Made by :class:`vrpguide.simulation.inputs.InputStream` from its generators
    and settings; keeps the generators, the powers and the state alive while
    the kernel uses them (a stream in the kernel cannot be copied).
    """

    def __init__(self, handle, draws, steps, noise, silent, current_columns, model, step, current_generators):
        self.handle = handle
        state = self.state = _Stream()
        state.normal, state.standard_normal = draws
        state.width = closed_loop.INPUT_LAYOUT.size
        self.keep = []  # the generators and the powers whose addresses the state holds
        state.noise_fields = len(noise)
        for k, (columns, std, generator, skip) in enumerate(noise):
            state.noise_column[k], state.noise_std[k] = columns.start, std
            state.noise[k] = self._source(generator, skip)
        state.silent_fields = len(silent)
        for k, columns in enumerate(silent):
            state.silent_column[k] = columns.start
        state.current_column = current_columns.start
        kind = state.current_kind = KINDS[type(model)]
        if kind == CONSTANT:
            state.row[:] = (model.speed, model.direction, model.vertical)
        else:
            state.current[0] = self._source(current_generators[0], 0)
            state.current[1] = self._source(current_generators[1], steps)  # the same stream, from its start
        if kind == GAUSS_MARKOV:
            factor = math.exp(-step / model.time_constant)
            gain = math.sqrt(1 - factor**2)
            state.row[:] = (model.speed, model.direction, model.vertical)
            state.scale[:] = (model.speed_std * gain, model.direction_std * gain)
            for k in range(2):
                self._recursion(state.gauss_markov[k], current.FirstOrderRecursion(factor, 0.0, steps))
        elif kind == MSS_PROFILE:
            state.row[2] = model.vertical
            parts = current.mss_profile_parts(model, step, steps)
            for k, part in enumerate(parts):
                target = state.part[k]
                for name in ("initial", "constant", "last", "first"):
                    setattr(target, name, getattr(part, name))
                self._recursion(target.rec, current.FirstOrderRecursion(part.a, part.last, steps - part.first))

    def _source(self, generator, skip):
        self.keep.append(generator)
        return _Source(generator.bit_generator.ctypes.bit_generator.value, skip)

    def _recursion(self, target, recursion):
        """Copy a fresh :class:`~vrpguide.simulation.current.FirstOrderRecursion` into the kernel's state."""
        target.factor, target.previous, target.carry = recursion.factor, recursion.previous, 0.0
        target.offset, target.position, target.block = 0, 0, recursion.block
        target.length = recursion.length
        if recursion.powers is not None:
            self.keep.append(recursion.powers)
            target.powers = recursion.powers.ctypes.data
            short = recursion.length % recursion.block
            if short:
                last = recursion.last_block_powers()
                self.keep.append(last)
                target.last_powers = last.ctypes.data

    def fill(self, out):
        """Write the next ``out.shape[0]`` rows into ``out`` (float64, unit column stride, whole-element rows);
        returns how many of the values written are not finite."""
        state, rows = ctypes.byref(self.state), out.shape[0]
        return self.handle.vrpguide_inputs_fill(state, out.ctypes.data, rows, out.strides[0] // 8)


def fillable(out):
    """True when the kernel can write ``out`` in place: aligned, writeable float64 rows with unit column stride."""
    return (
        out.dtype == np.float64
        and out.flags.aligned
        and out.flags.writeable
        and (out.shape[0] < 2 or out.strides[0] % 8 == 0)
        and out.strides[1] == 8
    )


FILL_ARGUMENTS = [_POINTER, _POINTER, _I64, _I64]  # vrpguide_inputs_fill(stream, out, rows, row stride)


def kernel():
    """``(handle, draws)`` of the loaded, checked kernel, or None (the inputs are then drawn in NumPy)."""
    from vrpguide.native import run_kernels

    return run_kernels.configured(_configure)


def _configure(library):
    """The kernel's functions on ``library``, checked against NumPy: ``(handle, draws)``, or None."""
    draws = _numpy_draws()
    if draws is None:
        return None
    handle = library._cdll
    handle.vrpguide_inputs_fill.restype = _I64
    handle.vrpguide_inputs_fill.argtypes = FILL_ARGUMENTS
    handle.keep_alive = library
    return (handle, draws) if _agrees_with_numpy(handle, draws) else None


def _agrees_with_numpy(handle, draws):
    """The kernel's inputs equal NumPy's, bit for bit, on short streams of every model (in pieces across blocks)."""
    from vrpguide.simulation import inputs

    models = (
        current.ConstantCurrent(0.3, 1.0, 0.1),
        current.GaussMarkovCurrent(speed=0.02, speed_std=0.05, time_constant=5.0),  # its speed clipped at zero
        current.GaussMarkovCurrent(time_constant=0.01),
        current.GaussMarkovCurrent(time_constant=1e-5),  # memoryless: factor exp(-25000) = 0
        current.MssCurrentProfile(),
    )
    steps, step = 3600, 0.25  # the MSS onsets at 500 s and 800 s fall inside; blocks of 1024 end inside
    for model in models:
        whole = inputs.InputStream.of((0.1, 0.01), model, steps, step, seed=11)
        expected = whole.fill(np.empty((steps, inputs.closed_loop.INPUT_LAYOUT.size)))
        stream = inputs.InputStream.of((0.1, 0.01), model, steps, step, seed=11, kernel=(handle, draws))
        got = np.empty_like(expected)
        for start, stop in ((0, 1), (1, 1500), (1500, steps)):
            stream.fill(got[start:stop])
        if not stream.compiled or not np.array_equal(got, expected):
            return False
    return True
