"""The arithmetic floor of one compiled closed-loop period: its operations times this core's cost of each.

:func:`operation_counts` counts the instructions of a step Function
(``Function.n_instructions``/``instruction_id``) by kind; a sine and a cosine
of the same value count as one ``sincos`` (the compiler makes one libm call
of them), and a call of a one-dimensional interpolant of one value (the drag
table) as a ``table lookup``.  Constants, inputs and outputs are moves, counted but free.

:func:`operation_costs` times each kind on this core with small C kernels
compiled by :func:`vrpguide.native.compiled.build` with the library's own
flags (the min/max and the lookups are the generated code's own text from
:mod:`vrpguide.native.fast_paths`): ``independent`` runs eight independent
chains (the throughput: what a kind costs when the out-of-order core overlaps
it with other work), ``dependent`` one chain (the latency).  The floor is
``sum(count_k * independent_k)``: a straight-line step of thousands of
operations has ample independent work, so throughput, not latency, is its
bound.  It is a model, not a strict bound: kinds that run on different units
(the divider, the adders, a libm call's integer work) overlap, so a period can
come in under it; :func:`critical_path_us` is a strict lower bound (the
longest chain of dependent operations).  Both are in this thread's CPU time (so that time the thread spends
descheduled on a shared machine does not count) and the best of several
interleaved repeats: other work only ever slows a measurement down.  The floor leaves out the time
loop's own work per period (the finiteness checks and copies of the state
and log rows), so a measured period above it also holds that overhead.
"""

import ctypes

import casadi as ca

from vrpguide.native import compiled, fast_paths

MOVES = "moves (const, input, output)"
KINDS = (
    "add/sub",
    "mul",
    "div",
    "sqrt",
    "fabs",
    "fmin/fmax",
    "compare/select",
    "floor",
    "sincos",
    "sin",
    "cos",
    "atan2",
    "exp",
    "table lookup",
)
_OPERATIONS = {
    "add/sub": ("OP_ADD", "OP_SUB", "OP_TWICE", "OP_NEG"),
    "mul": ("OP_MUL", "OP_SQ"),
    "div": ("OP_DIV", "OP_INV"),
    "sqrt": ("OP_SQRT",),
    "fabs": ("OP_FABS",),
    "fmin/fmax": ("OP_FMIN", "OP_FMAX"),
    "compare/select": (
        "OP_LT",
        "OP_LE",
        "OP_EQ",
        "OP_NE",
        "OP_NOT",
        "OP_AND",
        "OP_OR",
        "OP_IF_ELSE_ZERO",
        "OP_SIGN",
    ),
    "floor": ("OP_FLOOR",),
    "atan2": ("OP_ATAN2",),
    "exp": ("OP_EXP",),
    MOVES: ("OP_CONST", "OP_INPUT", "OP_OUTPUT", "OP_ASSIGN", "OP_PARAMETER"),
}
_KIND_OF = {getattr(ca, name): kind for kind, names in _OPERATIONS.items() for name in names if hasattr(ca, name)}

_PRELUDE = r"""
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <time.h>
#define casadi_real double
#define casadi_int long long int
@FMIN@
@FMAX@
@INTERP1@
#if defined(__x86_64__) || defined(__i386__)
#define KEEP(v) __asm__ volatile("" : "+x"(v))
#elif defined(__aarch64__)
#define KEEP(v) __asm__ volatile("" : "+w"(v))
#else
#define KEEP(v) __asm__ volatile("" : "+m"(v))
#endif
#define N_IN 256
static const casadi_real drag_grid[@NG@] = {@GRID@};
static const casadi_real drag_values[@NG@] = {@VALUES@};
static casadi_real xs[N_IN], ys[N_IN];

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t); /* this thread's CPU time: immune to being descheduled */
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static double uniform(unsigned long long* s, double a, double b) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return a + (b - a) * (double)(*s >> 11) / 9007199254740992.0;
}
"""

# Kind: (the operation on a chain value ``@a``, with loop constants c = 0.5 and d = 0.999999999 and the i-th
# inputs x, y; the chain's start; the inputs' ranges).  A libm call or lookup feeds the chain through
# ``1e-300 * result``, which keeps the arguments the inputs' values (an exact no-op on them) but orders the calls.
_KERNELS = {
    "add/sub": ("@a = @a + c;", "0.25", None),
    "mul": ("@a = @a * d;", "0.25", None),
    "div": ("@a = c / @a;", "1.5", None),
    "sqrt": ("@a = sqrt(@a);", "1.5", None),
    "fabs": ("@a = -fabs(@a);", "0.25", None),
    "fmin/fmax": ("@a = casadi_fmin(@a, c);", "0.25", None),
    "compare/select": ("@a = (@a < c) ? d : 0;", "0.25", None),
    "floor": ("@a = floor(x + @a) * 1e-300;", "0", ("0.0, 100.0", "0.0, 0.0")),
    "sincos": ("s = sin(x + @a); t = cos(x + @a); @a = (s + t) * 1e-300;", "0", ("-3.14159, 3.14159", "0.0, 0.0")),
    "sin": ("@a = sin(x + @a) * 1e-300;", "0", ("-3.14159, 3.14159", "0.0, 0.0")),
    "cos": ("@a = cos(x + @a) * 1e-300;", "0", ("-3.14159, 3.14159", "0.0, 0.0")),
    "atan2": ("@a = atan2(y + @a, x) * 1e-300;", "0", ("1.0, 2.0", "-0.3, 0.3")),
    "exp": ("@a = exp(y + @a) * 1e-300;", "0", ("0.0, 0.0", "-3.0, 0.0")),
    "table lookup": (
        "x = x + @a; vrpguide_interp1(&s, drag_grid, @NG@, drag_values, &x, 0, 1); @a = s * 1e-300;",
        "0",
        ("drag_grid[0], drag_grid[@NG@ - 1]", "0.0, 0.0"),
    ),
}

_KERNEL = r"""
__attribute__((noinline)) static double kernel_@INDEX@(int chains, long long n) {
  unsigned long long seed = 12345;
  casadi_real c = 0.5, d = 0.999999999, start, x, y, s, t;
  casadi_real a0 = @A@, a1 = @A@, a2 = @A@, a3 = @A@, a4 = @A@, a5 = @A@, a6 = @A@, a7 = @A@;
  long long i;
  for (i = 0; i < N_IN; ++i) {
    xs[i] = uniform(&seed, @XRANGE@);
    ys[i] = uniform(&seed, @YRANGE@);
  }
  (void) s; (void) t; (void) x; (void) y;
  KEEP(c);
  KEEP(d);
  start = now();
  if (chains == 1) {
    for (i = 0; i < n; ++i) {
      x = xs[i & (N_IN - 1)]; y = ys[i & (N_IN - 1)];
      @STEP0@ KEEP(a0);
    }
  } else {
    for (i = 0; i < n; ++i) {
@STEPS@
    }
  }
  return (now() - start) / ((double)n * chains) * 1e9;
}
"""


def _kernel_source():
    from vrpguide.vehicles import remus100

    params = remus100.DEFAULT_PARAMETERS
    text = _PRELUDE
    for index, (kind, (step, start, ranges)) in enumerate(_KERNELS.items()):
        xrange, yrange = ranges or ("0.0, 0.0", "0.0, 0.0")
        steps = "\n".join(
            f"      x = xs[(i * 8 + {j}) & (N_IN - 1)]; y = ys[(i * 8 + {j}) & (N_IN - 1)]; "
            + step.replace("@a", f"a{j}")
            + f" KEEP(a{j});"
            for j in range(8)
        )
        text += (
            _KERNEL.replace("@INDEX@", str(index))
            .replace("@A@", start)
            .replace("@XRANGE@", xrange)
            .replace("@YRANGE@", yrange)
            .replace("@STEP0@", step.replace("@a", "a0"))
            .replace("@STEPS@", steps)
        )
    text += '\n__attribute__((visibility("default"))) double vrpguide_floor_kernel(int k, int chains, long long n) {\n'
    text += "  switch (k) {\n"
    text += "".join(f"    case {i}: return kernel_{i}(chains, n);\n" for i in range(len(_KERNELS)))
    text += "  }\n  return -1;\n}\n"
    for key, value in (
        ("@FMIN@", fast_paths.FMIN),
        ("@FMAX@", fast_paths.FMAX),
        ("@INTERP1@", fast_paths.INTERP1),
        ("@NG@", str(len(params.cylinder_reynolds))),
        ("@GRID@", ", ".join(repr(float(v)) for v in params.cylinder_reynolds)),
        ("@VALUES@", ", ".join(repr(float(v)) for v in params.cylinder_drag)),
    ):
        text = text.replace(key, value)
    return {"vrpguide_floor_kernels.c": text}


def _kind(function, k):
    """The kind of instruction ``k`` of ``function`` (a sine or cosine: ``sincos``)."""
    op = function.instruction_id(k)
    if op in (ca.OP_SIN, ca.OP_COS):
        return "sincos"
    if op == ca.OP_CALL:
        outputs = function.instruction_output(k)
        return "table lookup" if len([o for o in outputs if o >= 0]) == 1 else "other"
    return _KIND_OF.get(op, "other")


def critical_path_us(function: ca.Function, costs: dict) -> float:
    """The longest chain of dependent instructions of ``function`` at the ``dependent`` costs (us).

    A lower bound on a period however wide the core: each operation waits for
    its inputs.  Moves cost nothing; a sine and a cosine each cost a ``sincos``.
    """
    ready = {}  # work slot -> when its value is ready (ns)
    longest = 0.0
    for k in range(function.n_instructions()):
        op = function.instruction_id(k)
        if op in (ca.OP_INPUT, ca.OP_CONST):
            done = 0.0
        else:
            kind = _kind(function, k)
            latency = costs[kind]["dependent"] if kind in costs else 0.0
            done = max([ready.get(i, 0.0) for i in function.instruction_input(k) if i >= 0] or [0.0]) + latency
        if op == ca.OP_OUTPUT:
            longest = max(longest, done)
            continue
        for slot in function.instruction_output(k):
            if slot >= 0:
                ready[slot] = done
    return longest * 1e-3


def operation_counts(function: ca.Function) -> dict:
    """``{kind: count}`` of the instructions of the SX Function ``function`` (kinds of :data:`KINDS`)."""
    counts = dict.fromkeys(KINDS, 0)
    counts[MOVES] = 0
    counts["other"] = 0
    writer = {}  # work slot -> the instruction that last wrote it
    sines, cosines = set(), set()
    for k in range(function.n_instructions()):
        op = function.instruction_id(k)
        inputs, outputs = function.instruction_input(k), function.instruction_output(k)
        if op == ca.OP_SIN:
            sines.add(writer.get(inputs[0], ("input", inputs[0])))
        elif op == ca.OP_COS:
            cosines.add(writer.get(inputs[0], ("input", inputs[0])))
        else:
            counts[_kind(function, k)] += 1
        if op not in (ca.OP_OUTPUT,):
            for slot in outputs:
                if slot >= 0:
                    writer[slot] = k
    both = sines & cosines
    counts["sincos"], counts["sin"], counts["cos"] = len(both), len(sines - both), len(cosines - both)
    return counts


def operation_costs(repeats: int = 7, seconds: float = 0.002, between=None) -> dict:
    """``{kind: {"independent": ns, "dependent": ns}}``: this core's cost of one operation of each kind.

    The best of ``repeats`` interleaved measurements of about ``seconds`` each
    (sized by a first short run); ``between()``, if given, runs after each
    round (to interleave the measurement the floor is compared with).  Raises
    :class:`vrpguide.native.compiled.BuildError` without a C compiler.
    """
    library = compiled.build_and_load(_kernel_source(), [], title="the floor kernels")  # verified, as every library
    kernel = library._cdll.vrpguide_floor_kernel
    kernel.restype = ctypes.c_double
    kernel.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_longlong]
    rounds = {}
    for index, kind in enumerate(KINDS):
        for chains in (1, 8):
            trial = min(kernel(index, chains, 200) for _ in range(3))  # ns per operation
            rounds[kind, chains] = max(int(seconds * 1e9 / (max(trial, 0.01) * chains)), 1)
    samples = {key: [] for key in rounds}
    for _ in range(repeats):
        for index, kind in enumerate(KINDS):
            for chains in (1, 8):
                samples[kind, chains].append(kernel(index, chains, rounds[kind, chains]))
        if between is not None:
            between()
    return {kind: {"independent": min(samples[kind, 8]), "dependent": min(samples[kind, 1])} for kind in KINDS}


def floor_estimate(counts: dict, costs: dict) -> dict:
    """The floor of the operations ``counts`` at the ``costs``: total, arithmetic alone, and per kind (us).

    ``latency_sum_us`` is the same sum at the dependent-chain costs: the time of
    the operations one after another, for comparison (not a bound).
    """
    per_kind = {kind: counts.get(kind, 0) * costs[kind]["independent"] * 1e-3 for kind in KINDS}
    libm = ("floor", "sincos", "sin", "cos", "atan2", "exp")
    return {
        "floor_us": sum(per_kind.values()),
        "floor_arithmetic_us": sum(v for kind, v in per_kind.items() if kind not in libm),
        "latency_sum_us": sum(counts.get(kind, 0) * costs[kind]["dependent"] * 1e-3 for kind in KINDS),
        "floor_by_kind_us": per_kind,
    }
