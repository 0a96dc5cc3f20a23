"""The statistics behind :func:`vrpguide.simulation.metrics.metrics` in compiled code, bit for bit the same.

A batch computes the metrics of every run; in numpy they held the GIL for a
quarter of a run's time, so threads stopped scaling.  This C kernel computes the
same sums, maxima, counts and times from the trajectory's arrays (views of the
record, any row stride) with the GIL released.  Every sum is NumPy's pairwise
summation of the same values in the same order (``pairwise`` below follows
``numpy/_core/src/umath/loops_utils.h.src``: blocks of 8 accumulators up to 128
values, halves at multiples of 8 above), so the metrics of a whole trajectory
are NumPy's bit for bit (the tests compare them on every built-in scenario and
law).

The kernel also accumulates: fed a run chunk by chunk (:class:`Accumulator`,
for runs that keep only every k-th row), it sums each chunk pairwise and adds
the chunks' sums, so those metrics equal the whole run's to rounding
(counts, maxima and times exactly).

:func:`kernel` builds the kernel on first use (in the library of
:mod:`vrpguide.native.run_kernels`, with the default IEEE flags) and returns None
where no compiler works: :mod:`~vrpguide.simulation.metrics` then computes the
same values in NumPy.
"""

import ctypes
import math
import threading

import numpy as np

MAX_INPUTS = 16  # saturation counters: a vehicle with more inputs is measured in NumPy
# Entries of the totals (doubles) the kernel accumulates over a run.
TOTALS = (
    "rows", "sq_all_0", "sq_all_1", "sq_all_2", "max_all_0", "max_all_1", "max_all_2",
    "sq_settled_0", "sq_settled_1", "sq_settled_2", "max_settled_0", "max_settled_1", "max_settled_2", "settled",
    "sq_rudder", "sq_stern", "abs_propeller", "rate_rudder", "rate_stern", "rate_sq_rudder", "rate_sq_stern",
    "rates", "previous_rudder", "previous_stern",
    "window_sq_cross_0", "window_sq_vertical_0", "window_max_cross_0", "window_max_vertical_0", "window_0",
    "window_sq_cross_1", "window_sq_vertical_1", "window_max_cross_1", "window_max_vertical_1", "window_1",
    "lyapunov_positive", "lyapunov_sq", "lyapunov_max", "ranges", "last_segment",
    *(f"saturated_{k}" for k in range(MAX_INPUTS)),
)  # fmt: skip
# Entries of each segment range (a stretch of rows on one active segment): point 0 is the body origin, 1 the VRP.
RANGE = (
    "segment", "begin", "end", "t0", "elevation", "first_settled", "settled", "sq_0", "sq_1", "sq_2",
    "max_0", "max_1", "max_2", "last_outside", "after_outside",
    "last_0", "after_0", "side_0", "over_0", "last_1", "after_1", "side_1", "over_1",
)  # fmt: skip
# The columns handed to the kernel (pointer and row stride, in elements, of each).
COLUMNS = (
    "time", "segment", "errors", "body", "vrp", "rudder", "stern", "propeller", "saturated", "lyapunov", "elevation",
)  # fmt: skip
SETTINGS = ("settle_time", "threshold", "window_start", "step", "inputs", "first_row")

_DEFINES = "\n".join(
    [f"#define T_{name.upper()} {k}" for k, name in enumerate(TOTALS)]
    + [f"#define R_{name.upper()} {k}" for k, name in enumerate(RANGE)]
    + [f"#define C_{name.upper()} {k}" for k, name in enumerate(COLUMNS)]
    + [f"#define S_{name.upper()} {k}" for k, name in enumerate(SETTINGS)]
    + [f"#define NT {len(TOTALS)}", f"#define NR {len(RANGE)}", f"#define MAX_INPUTS {MAX_INPUTS}"]
)

SOURCE = (
    r"""/* vrpguide metrics kernel: the sums, maxima, counts and times of vrpguide.simulation.metrics.
 * Generated from vrpguide/simulation/metrics_kernel.py; sums are NumPy's pairwise summation, bit for bit. */
#include <math.h>
#include <stddef.h>

#if defined(__GNUC__)
#define EXPORT __attribute__((visibility("default")))
#else
#define EXPORT
#endif

typedef long long i64;
"""
    + _DEFINES
    + r"""

/* The columns of the rows fed, and the rows a sum runs over (NULL: every row from first). */
typedef struct {
  const double* errors;
  const double* points[2];
  const double *rudder, *stern, *propeller, *lyapunov;
  i64 es, ps[2], as, ls;
  double step;
  const i64* rows;
} rows_t;

#define MAXK 6

/* The values row i contributes to each kind of sum. */
typedef void (*reader_t)(const rows_t* c, i64 i, double* v);

static void whole_values(const rows_t* c, i64 i, double* v) { /* e_k^2, rudder^2, stern plane^2, |n| */
  const double* e = c->errors + i * c->es;
  v[0] = e[0] * e[0];
  v[1] = e[1] * e[1];
  v[2] = e[2] * e[2];
  v[3] = c->rudder[i * c->as] * c->rudder[i * c->as];
  v[4] = c->stern[i * c->as] * c->stern[i * c->as];
  v[5] = fabs(c->propeller[i * c->as]);
}

static void rate_values(const rows_t* c, i64 i, double* v) { /* |d delta| / h of both fins, and their squares */
  const double r = fabs(c->rudder[(i + 1) * c->as] - c->rudder[i * c->as]) / c->step;
  const double s = fabs(c->stern[(i + 1) * c->as] - c->stern[i * c->as]) / c->step;
  v[0] = r;
  v[1] = s;
  v[2] = r * r;
  v[3] = s * s;
}

static void error_values(const rows_t* c, i64 i, double* v) { /* e_k^2 and the Lyapunov mismatch^2 */
  const i64 row = c->rows ? c->rows[i] : i;
  const double* e = c->errors + row * c->es;
  v[0] = e[0] * e[0];
  v[1] = e[1] * e[1];
  v[2] = e[2] * e[2];
  if (c->lyapunov) {
    const double m = c->lyapunov[row * c->ls + 1] - c->lyapunov[row * c->ls];
    v[3] = m * m;
  } else {
    v[3] = 0.0;
  }
}

static void window_values(const rows_t* c, i64 i, double* v) { /* cross^2, vertical^2 at both points */
  const i64 row = c->rows[i];
  const double* b = c->points[0] + row * c->ps[0];
  const double* q = c->points[1] + row * c->ps[1];
  v[0] = b[0] * b[0];
  v[1] = b[1] * b[1];
  v[2] = q[0] * q[0];
  v[3] = q[1] * q[1];
}

/* NumPy's pairwise sum (loops_utils.h.src) of the values of n rows from first, k kinds at once: the same
 * tree for each kind as NumPy builds for an array of those n values. */
static void pairwise(const rows_t* c, reader_t read, i64 first, i64 n, int k, double* sum) {
  double v[MAXK];
  int j;
  if (n < 8) {
    i64 i;
    for (j = 0; j < k; ++j) sum[j] = -0.0;
    for (i = 0; i < n; ++i) {
      read(c, first + i, v);
      for (j = 0; j < k; ++j) sum[j] += v[j];
    }
  } else if (n <= 128) {
    double r[8][MAXK];
    i64 i;
    int m;
    for (m = 0; m < 8; ++m) {
      read(c, first + m, v);
      for (j = 0; j < k; ++j) r[m][j] = v[j];
    }
    for (i = 8; i < n - (n % 8); i += 8) {
      for (m = 0; m < 8; ++m) {
        read(c, first + i + m, v);
        for (j = 0; j < k; ++j) r[m][j] += v[j];
      }
    }
    for (j = 0; j < k; ++j) {
      sum[j] = ((r[0][j] + r[1][j]) + (r[2][j] + r[3][j])) + ((r[4][j] + r[5][j]) + (r[6][j] + r[7][j]));
    }
    for (; i < n; ++i) {
      read(c, first + i, v);
      for (j = 0; j < k; ++j) sum[j] += v[j];
    }
  } else {
    double left[MAXK], right[MAXK];
    i64 half = n / 2;
    half -= half % 8;
    pairwise(c, read, first, half, k, left);
    pairwise(c, read, first + half, n - half, k, right);
    for (j = 0; j < k; ++j) sum[j] = left[j] + right[j];
  }
}

/* Adds to out[j] the sums NumPy's add.reduce gives for the values of n rows (its reduction starts from 0). */
static void add_sums(const rows_t* c, reader_t read, i64 first, i64 n, int k, double* const* out) {
  double sum[MAXK];
  int j;
  if (n <= 0) return;
  pairwise(c, read, first, n, k, sum);
  for (j = 0; j < k; ++j) *out[j] += 0.0 + sum[j];
}

/* The largest of m and x, NaN once either is NaN (NumPy's maximum). */
static double largest(double m, double x) { return (isnan(x) || x > m) ? x : m; }

static double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : (x == 0.0 ? 0.0 : x)); }

/* hypot(a, b) > threshold, as NumPy's hypot decides it: hypot only where a^2 + b^2 is within 1e-9 of
 * threshold^2 (elsewhere the rounding of either cannot change the answer). */
static int beyond(double a, double b, double threshold) {
  const double s = a * a + b * b, limit = threshold * threshold;
  if (s > limit * (1.0 + 1e-9)) return 1;
  if (s < limit * (1.0 - 1e-9)) return 0;
  return hypot(a, b) > threshold;
}

/* Number of stretches of equal consecutive entries of segment (the segment ranges of n rows). */
EXPORT i64 vrpguide_metrics_ranges(const i64* segment, i64 stride, i64 n) {
  i64 i, count = n > 0 ? 1 : 0;
  for (i = 1; i < n; ++i) count += segment[i * stride] != segment[(i - 1) * stride];
  return count;
}

/* Feeds n rows (columns[C_*] with row strides strides[C_*], in elements; lyapunov NULL for the LOS laws)
 * into totals (NT doubles) and ranges (capacity rows of NR), starting from totals as a previous call left
 * them (all zero, with the maxima at -inf, before the first).  scratch: n 64-bit words; flags: n bytes.
 * Returns 0, 1 when the ranges exceed capacity, 2 for more than MAX_INPUTS inputs. */
EXPORT int vrpguide_metrics_feed(const double* settings, const void* const* columns, const i64* strides, i64 n,
                                 double* totals, double* ranges, i64 capacity, double* scratch,
                                 unsigned char* flags) {
  const double* time = (const double*)columns[C_TIME];
  const i64* segment = (const i64*)columns[C_SEGMENT];
  const double* errors = (const double*)columns[C_ERRORS];
  const double* points[2];
  const double* rudder = (const double*)columns[C_RUDDER];
  const double* stern = (const double*)columns[C_STERN];
  const double* propeller = (const double*)columns[C_PROPELLER];
  const unsigned char* saturated = (const unsigned char*)columns[C_SATURATED];
  const double* lyapunov = (const double*)columns[C_LYAPUNOV];
  const double* elevation = (const double*)columns[C_ELEVATION];
  const i64 ts = strides[C_TIME], ss = strides[C_SEGMENT], es = strides[C_ERRORS], as = strides[C_RUDDER];
  const i64 sats = strides[C_SATURATED], ls = strides[C_LYAPUNOV], els = strides[C_ELEVATION];
  const i64 ps[2] = {strides[C_BODY], strides[C_VRP]};
  const double settle = settings[S_SETTLE_TIME], threshold = settings[S_THRESHOLD];
  const double window = settings[S_WINDOW_START], step = settings[S_STEP];
  const i64 inputs = (i64)settings[S_INPUTS];
  const double first_row = settings[S_FIRST_ROW];
  i64 i, k, p, r = (i64)totals[T_RANGES] - 1, first_range;
  double* range = r >= 0 ? ranges + r * NR : NULL;
  points[0] = (const double*)columns[C_BODY];
  points[1] = (const double*)columns[C_VRP];
  if (inputs > MAX_INPUTS) return 2;
  if (n <= 0) return 0;
  first_range = r < 0 ? 0 : r;
  /* Row by row: the segment ranges, the settled rows, maxima, counts, the last rows outside the ball. */
  for (i = 0; i < n; ++i) {
    const double t = time[i * ts];
    const double* e = errors + i * es;
    double size, settled;
    if (r < 0 || (double)segment[i * ss] != totals[T_LAST_SEGMENT]) {
      if (++r >= capacity) return 1;
      range = ranges + r * NR;
      range[R_SEGMENT] = (double)segment[i * ss];
      range[R_BEGIN] = first_row + (double)i;
      range[R_T0] = t;
      range[R_ELEVATION] = elevation[i * els];
      range[R_FIRST_SETTLED] = -1.0;
      range[R_SETTLED] = 0.0;
      for (k = 0; k < 3; ++k) range[R_SQ_0 + k] = 0.0, range[R_MAX_0 + k] = -INFINITY;
      range[R_LAST_OUTSIDE] = -1.0;
      range[R_AFTER_OUTSIDE] = NAN;
      for (p = 0; p < 2; ++p) {
        range[R_LAST_0 + 4 * p] = -1.0;
        range[R_AFTER_0 + 4 * p] = NAN;
        range[R_SIDE_0 + 4 * p] = sign(points[p][i * ps[p]]);
        range[R_OVER_0 + 4 * p] = -INFINITY;
      }
      totals[T_LAST_SEGMENT] = (double)segment[i * ss];
      totals[T_RANGES] = (double)(r + 1);
    }
    range[R_END] = first_row + (double)i + 1.0;
    settled = (t - range[R_T0]) >= settle;
    flags[i] = (unsigned char)(settled ? 1 : 0);
    for (k = 0; k < 3; ++k) {
      totals[T_MAX_ALL_0 + k] = largest(totals[T_MAX_ALL_0 + k], fabs(e[k]));
      if (settled) {
        totals[T_MAX_SETTLED_0 + k] = largest(totals[T_MAX_SETTLED_0 + k], fabs(e[k]));
        range[R_MAX_0 + k] = largest(range[R_MAX_0 + k], fabs(e[k]));
      }
    }
    if (settled) {
      totals[T_SETTLED] += 1.0;
      range[R_SETTLED] += 1.0;
      if (range[R_FIRST_SETTLED] < 0.0) range[R_FIRST_SETTLED] = first_row + (double)i;
    }
    size = sqrt((e[0] * e[0] + e[1] * e[1]) + e[2] * e[2]);
    if (size > threshold) {
      range[R_LAST_OUTSIDE] = first_row + (double)i;
    } else if (range[R_LAST_OUTSIDE] == first_row + (double)i - 1.0) {
      range[R_AFTER_OUTSIDE] = t;
    }
    for (p = 0; p < 2; ++p) {
      const double* point = points[p] + i * ps[p];
      double* last = range + R_LAST_0 + 4 * p;
      if (beyond(point[0], point[1], threshold)) {
        *last = first_row + (double)i;
      } else if (*last == first_row + (double)i - 1.0) {
        range[R_AFTER_0 + 4 * p] = t;
      }
      if (range[R_SIDE_0 + 4 * p] != 0.0) {
        range[R_OVER_0 + 4 * p] = largest(range[R_OVER_0 + 4 * p], -range[R_SIDE_0 + 4 * p] * point[0]);
      }
      if (t >= window) {
        totals[T_WINDOW_MAX_CROSS_0 + 5 * p] = largest(totals[T_WINDOW_MAX_CROSS_0 + 5 * p], fabs(point[0]));
        totals[T_WINDOW_MAX_VERTICAL_0 + 5 * p] = largest(totals[T_WINDOW_MAX_VERTICAL_0 + 5 * p], fabs(point[1]));
        totals[T_WINDOW_0 + 5 * p] += 1.0;
      }
    }
    for (k = 0; k < inputs; ++k) totals[T_SATURATED_0 + k] += saturated[i * sats + k] != 0;
    if (lyapunov) {
      const double mismatch = lyapunov[i * ls + 1] - lyapunov[i * ls];
      totals[T_LYAPUNOV_MAX] = largest(totals[T_LYAPUNOV_MAX], mismatch);
      if (settled && lyapunov[i * ls + 1] > 0.0) totals[T_LYAPUNOV_POSITIVE] += 1.0;
    }
  }
  /* Sums: pairwise over this call's rows (a whole trajectory in one call is NumPy's sum exactly). */
  {
    rows_t c;
    i64* rows = (i64*)scratch; /* row indices of a masked sum */
    i64 count;
    c.errors = errors;
    c.points[0] = points[0];
    c.points[1] = points[1];
    c.rudder = rudder;
    c.stern = stern;
    c.propeller = propeller;
    c.lyapunov = lyapunov;
    c.es = es;
    c.ps[0] = ps[0];
    c.ps[1] = ps[1];
    c.as = as;
    c.ls = ls;
    c.step = step;
    c.rows = NULL;
    {
      double* out[6] = {totals + T_SQ_ALL_0, totals + T_SQ_ALL_1, totals + T_SQ_ALL_2,
                        totals + T_SQ_RUDDER, totals + T_SQ_STERN, totals + T_ABS_PROPELLER};
      add_sums(&c, whole_values, 0, n, 6, out);
    }
    if (totals[T_ROWS] > 0.0) { /* the rate from the previous call's last row */
      const double rate_r = fabs(rudder[0] - totals[T_PREVIOUS_RUDDER]) / step;
      const double rate_s = fabs(stern[0] - totals[T_PREVIOUS_STERN]) / step;
      totals[T_RATE_RUDDER] += rate_r;
      totals[T_RATE_STERN] += rate_s;
      totals[T_RATE_SQ_RUDDER] += rate_r * rate_r;
      totals[T_RATE_SQ_STERN] += rate_s * rate_s;
      totals[T_RATES] += 1.0;
    }
    {
      double* out[4] = {totals + T_RATE_RUDDER, totals + T_RATE_STERN, totals + T_RATE_SQ_RUDDER,
                        totals + T_RATE_SQ_STERN};
      add_sums(&c, rate_values, 0, n - 1, 4, out);
      totals[T_RATES] += (double)(n - 1);
    }
    totals[T_PREVIOUS_RUDDER] = rudder[(n - 1) * as];
    totals[T_PREVIOUS_STERN] = stern[(n - 1) * as];
    for (; first_range <= r; ++first_range) { /* each range's settled rows: a stretch of consecutive rows */
      double* part = ranges + first_range * NR;
      const double from = part[R_FIRST_SETTLED] > first_row ? part[R_FIRST_SETTLED] : first_row;
      const i64 begin = (i64)(from - first_row), end = (i64)(part[R_END] - first_row);
      double* out[4] = {part + R_SQ_0, part + R_SQ_1, part + R_SQ_2, NULL};
      if (part[R_FIRST_SETTLED] < 0.0 || end <= begin) continue;
      add_sums(&c, error_values, begin, end - begin, 3, out);
    }
    count = 0; /* the settled rows */
    for (i = 0; i < n; ++i) {
      if (flags[i]) rows[count++] = i;
    }
    c.rows = rows;
    {
      double lyapunov_sum = 0.0;
      double* out[4] = {totals + T_SQ_SETTLED_0, totals + T_SQ_SETTLED_1, totals + T_SQ_SETTLED_2, &lyapunov_sum};
      add_sums(&c, error_values, 0, count, 4, out);
      if (lyapunov) totals[T_LYAPUNOV_SQ] += lyapunov_sum;
    }
    count = 0; /* the rows of the window */
    for (i = 0; i < n; ++i) {
      if (time[i * ts] >= window) rows[count++] = i;
    }
    {
      double* out[4] = {totals + T_WINDOW_SQ_CROSS_0, totals + T_WINDOW_SQ_VERTICAL_0, totals + T_WINDOW_SQ_CROSS_1,
                        totals + T_WINDOW_SQ_VERTICAL_1};
      add_sums(&c, window_values, 0, count, 4, out);
    }
  }
  totals[T_ROWS] += (double)n;
  return 0;
}
"""
)


def kernel():
    """The loaded kernel (``ctypes.CDLL``), or None where no compiler can build it (quietly: the NumPy code of
    :func:`vrpguide.simulation.metrics.reference_metrics` gives the same values).  Part of the library of
    :mod:`vrpguide.native.run_kernels`."""
    from vrpguide.native import run_kernels

    return run_kernels.configured(_configure)


def _configure(library):
    """The kernel's functions on ``library``: its handle."""
    handle = library._cdll
    handle.vrpguide_metrics_ranges.restype = ctypes.c_longlong
    handle.vrpguide_metrics_ranges.argtypes = [ctypes.c_void_p, ctypes.c_longlong, ctypes.c_longlong]
    handle.vrpguide_metrics_feed.restype = ctypes.c_int
    handle.vrpguide_metrics_feed.argtypes = (
        [ctypes.c_void_p] * 3
        + [ctypes.c_longlong]
        + [ctypes.c_void_p] * 2
        + [ctypes.c_longlong]
        + [ctypes.c_void_p] * 2
    )
    handle.keep_alive = library
    return handle


T = {name: k for k, name in enumerate(TOTALS)}
R = {name: k for k, name in enumerate(RANGE)}


def _column(array, column=0):
    """``(pointer, row stride in elements)`` of ``array[:, column]`` (``array`` 1-D: the array itself)."""
    itemsize = array.dtype.itemsize
    if array.ndim == 1:
        return array.ctypes.data, array.strides[0] // itemsize
    return array.ctypes.data + column * array.strides[1], array.strides[0] // itemsize


def _usable(array, dtype):
    """``array`` as ``dtype`` with strides in whole elements and unit column stride (a copy only if needed)."""
    array = np.asarray(array)
    if array.dtype != dtype:
        array = array.astype(dtype)
    itemsize = array.dtype.itemsize
    ok = all(s % itemsize == 0 for s in array.strides) and (array.ndim == 1 or array.strides[1] == itemsize)
    return array if ok and array.flags.aligned else np.ascontiguousarray(array)


class State:
    """The kernel's running totals and segment ranges for one run (fed with :meth:`feed`)."""

    def __init__(self, capacity, inputs):
        self.totals = np.zeros(len(TOTALS))
        for name in TOTALS:
            if name.startswith(("max_", "window_max_", "lyapunov_max")):
                self.totals[T[name]] = -math.inf
        self.ranges = np.zeros((max(int(capacity), 1), len(RANGE)))
        self.inputs = int(inputs)
        self._lock = threading.Lock()

    @property
    def range_count(self):
        return int(self.totals[T["ranges"]])

    def feed(self, handle, settings, time, segment, errors, body, vrp, applied, fins, saturated, lyapunov, elevation,
             first_row):  # fmt: skip
        """Feed rows (arrays with the columns the metrics read; ``fins`` = indices of rudder, stern, propeller)."""
        n = int(time.shape[0])
        if n == 0:
            return
        time = _usable(time, np.float64)
        segment = _usable(segment, np.int64)
        errors = _usable(errors, np.float64)
        body = _usable(body, np.float64)
        vrp = _usable(vrp, np.float64)
        applied = _usable(applied, np.float64)
        saturated = _usable(saturated, np.bool_)
        elevation = _usable(elevation, np.float64)
        pointers = [
            _column(time),
            _column(segment),
            _column(errors),
            _column(body, 1),
            _column(vrp, 1),
            *(_column(applied, k) for k in fins),
            _column(saturated) if saturated.ndim == 1 else (saturated.ctypes.data, saturated.strides[0]),
            (0, 0),
            _column(elevation, 1),
        ]
        if lyapunov is not None:
            lyapunov = _usable(lyapunov, np.float64)
            pointers[COLUMNS.index("lyapunov")] = _column(lyapunov, 2)
        columns = (ctypes.c_void_p * len(COLUMNS))(*[p or None for p, _ in pointers])
        strides = np.array([s for _, s in pointers], dtype=np.int64)
        values = np.array([*settings, float(self.inputs), float(first_row)])
        scratch = np.empty(n)
        flags = np.empty(n, dtype=np.uint8)
        with self._lock:
            flag = handle.vrpguide_metrics_feed(
                values.ctypes.data, columns, strides.ctypes.data, n, self.totals.ctypes.data,
                self.ranges.ctypes.data, self.ranges.shape[0], scratch.ctypes.data, flags.ctypes.data,
            )  # fmt: skip
        if flag == 1:
            raise RuntimeError(f"more segment ranges than the {self.ranges.shape[0]} reserved")
        if flag:
            raise ValueError(f"the metrics kernel takes at most {MAX_INPUTS} inputs, got {self.inputs}")


def range_count(handle, segment):
    """Number of segment ranges of the array ``segment`` (stretches of equal consecutive entries)."""
    segment = _usable(segment, np.int64)
    pointer, stride = _column(segment)
    return int(handle.vrpguide_metrics_ranges(pointer, stride, segment.shape[0]))
