"""Build, verify and load the compiled library: three small steps, and the fallback.

* :func:`build` compiles C sources with the system compiler (``$CC`` or
  ``cc``) using ``-O3 -std=c99 -Wall -Wextra -Werror -Wno-unused-parameter``
  with hidden visibility, so that only the ``vrpguide_`` API is exported.  It
  refuses compiler commands that break IEEE 754 semantics (``-ffast-math``,
  ``-Ofast``, ``-ffinite-math-only`` and the like, :data:`UNSAFE_MATH_FLAGS`):
  they compile the NaN checks away and, in a shared library, switch the whole
  process to flush-to-zero.  Every library also carries a small check unit
  (:data:`CHECK_SOURCE`): its identity and an IEEE self-test, and an ``#error``
  if the compiler was put in a fast-math mode behind the command's back.
  ``CFLAGS`` and the like are not read.
* The library is cached as ``libvrpguide-<key>-<digest>.so``: ``key`` hashes
  the sources, the flags and the compiler; ``digest`` is the SHA-256 of the key
  and the library's bytes, written at build time.  Each build compiles in its
  own ``build-*`` folder (locked while it runs, so that a folder left by a
  killed build is recognized and removed) and installs the result by one atomic
  rename.  A cached file whose bytes do not match its digest (truncated,
  emptied, overwritten) is removed and rebuilt, never opened.
* :func:`load` checks the digest, opens the library with ctypes, checks that it
  was built for its key and runs the self-test: NaN and infinity detected,
  subnormals kept; and that opening it did not switch the process to
  flush-to-zero.  :class:`CompiledFunction` reads each function's sizes from
  the library itself and checks every array handed to C (size, dtype, C order,
  alignment, writeability, no overlap).
* :func:`default_library` does all this for a vehicle's sources (the committed
  ``generated/<vehicle>/`` files, or sources generated in this process) and
  never raises: when the cache folder cannot be used (not writable, no home
  folder) it builds in a private temporary folder; when no compiler works it
  returns ``None`` and callers fall back to the CasADi virtual machine.  Each
  step that costs time or changes the plan prints one line on stderr
  (``vrpguide: ...``), once per process.

The cache folder is ``$VRPGUIDE_BUILD_DIR`` if set, else ``.build/`` (git-ignored)
in a source checkout, else ``$XDG_CACHE_HOME/vrpguide`` or ``$HOME/.cache/vrpguide``
(absolute paths only: an empty or unset ``HOME`` means no cache, never a folder
relative to the working directory).
"""

import contextlib
import ctypes
import ctypes.util
import dataclasses
import functools
import hashlib
import importlib.resources
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

try:
    import fcntl
except ImportError:  # not POSIX: build folders are then removed by age only
    fcntl = None

FLAGS = (
    "-O3",
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-Wno-unused-parameter",
    "-fPIC",
    "-shared",
    "-fvisibility=hidden",
    "-DGCC_HASCLASSVISIBILITY",
)
# Compiler options that break IEEE 754 semantics (NaN and infinity checks, signed zeros, subnormals).
UNSAFE_MATH_FLAGS = (
    "-ffast-math",
    "-Ofast",
    "-ffinite-math-only",
    "-fno-honor-nans",
    "-fno-honor-infinities",
    "-funsafe-math-optimizations",
    "-fassociative-math",
    "-freciprocal-math",
    "-fno-signed-zeros",
    "-ffp-model=fast",
    "-ffp-model=aggressive",
    "-fp-model=fast",
    "-mdaz-ftz",
    "-menable-unsafe-fp-math",
)
# Opt-in (``fused=True``): fused multiply-add and this machine's instruction set (measured: periods 10% shorter
# for the Remus 100, 19% for the NPS AUV).  Results then differ in the last bits from the default build and
# between machines; never -ffast-math.
FUSED_FLAGS = ("-march=native", "-ffp-contract=fast")
CASADI_INT = ctypes.c_longlong  # CasADi's default casadi_int (long long int)
REAL_POINTER = ctypes.POINTER(ctypes.c_double)
INT_POINTER = ctypes.POINTER(CASADI_INT)
LIBRARY_NAME = re.compile(r"libvrpguide-(?P<key>[0-9a-f]{20})-(?P<digest>[0-9a-f]{32})\.so")
CHECK_FILE = "vrpguide_build_check.c"
COMPILE_TIMEOUT_S = 900.0
STALE_UNLOCKED_BUILD_S = 3600.0  # a build folder without a lock file (an older version's, or killed at once)
LOCK_FILE = ".lock"

# The check unit compiled into every library: its identity (the build key) and an IEEE 754 self-test.
CHECK_SOURCE = r"""/* vrpguide build check: the library's identity and an IEEE 754 self-test. */
#include <math.h>

#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__) || \
    defined(__ASSOCIATIVE_MATH__) || defined(__RECIPROCAL_MATH__) || defined(__NO_SIGNED_ZEROS__)
#error "vrpguide needs IEEE 754 arithmetic: -ffast-math, -Ofast, -ffinite-math-only and the like break its NaN checks"
#endif

#if defined(__GNUC__)
#define VRPGUIDE_CHECK_EXPORT __attribute__((visibility("default")))
#else
#define VRPGUIDE_CHECK_EXPORT
#endif

/* The build key this library was compiled for. */
VRPGUIDE_CHECK_EXPORT const char* vrpguide_build_key(void) { return "@KEY@"; }

/* 0 when the arithmetic of this library is IEEE 754: nan_value (a NaN) is detected, infinity is not
 * finite, tiny (DBL_MIN) halves to a subnormal and back (no flush-to-zero, no denormals-are-zero).
 * Else a bit mask of the failed checks (1: NaN, 2: infinity, 4: flush-to-zero, 8: denormals-are-zero). */
VRPGUIDE_CHECK_EXPORT int vrpguide_ieee_self_test(double nan_value, double infinity, double tiny) {
  volatile double value = nan_value;
  volatile double big = infinity;
  volatile double half = tiny * 0.5;
  volatile double back;
  int failed = 0;
  if (!isnan(value) || isfinite(value) || value == value) failed |= 1;
  if (!isinf(big) || isfinite(big)) failed |= 2;
  if (!(half > 0.0)) failed |= 4;
  back = half * 2.0;
  if (back != tiny) failed |= 8;
  return failed;
}
"""
SELF_TEST_FAILURES = {
    1: "NaN is not detected",
    2: "infinity is taken as finite",
    4: "subnormals are flushed to zero",
    8: "subnormal inputs are read as zero",
}


class BuildError(RuntimeError):
    """No usable compiler, a refused compiler command, or a failed compile; the message says what was tried."""


class CacheError(RuntimeError):
    """The cache folder cannot be used (no home folder, not writable, not a folder); the message names it."""


class LibraryError(RuntimeError):
    """A library failed its verification: damaged, built for other sources, or not IEEE 754 (not opened or unused)."""


def _notice(text):
    print(f"vrpguide: {text}", file=sys.stderr, flush=True)


def _source_checkout():
    """The repository root when running from a source checkout, else None."""
    root = pathlib.Path(__file__).resolve().parents[2]
    if (root / "pyproject.toml").is_file() and (root / "generated").is_dir():
        return root
    return None


def generated_folder():
    """The committed generated C: the checkout's ``generated/`` or the installed package data."""
    root = _source_checkout()
    return root / "generated" if root is not None else importlib.resources.files("vrpguide") / "generated"


def generated_sources(vehicle_name):
    """``{file name: text}`` of the committed generated C of the vehicle ``vehicle_name``."""
    folder = generated_folder() / vehicle_name
    files = {}
    if folder.is_dir():
        files = {p.name: p.read_text(encoding="utf-8") for p in folder.iterdir() if p.name.endswith((".c", ".h"))}
    if not files:
        raise FileNotFoundError(f"no generated C sources in {folder}; run `python -m codegen`")
    return dict(sorted(files.items()))


def library_sources(vehicle):
    """The C sources of ``vehicle``'s library: committed where they are, else generated now (a few seconds)."""
    from vrpguide.native import c_source, registry

    if vehicle.name in registry.generated_vehicles():
        return generated_sources(vehicle.name)
    return c_source.library_source(vehicle)


def _home_folder():
    """``$HOME``, or the user's entry in the password database when ``HOME`` is unset; None when neither is usable."""
    home = os.environ.get("HOME")
    if home is None:
        try:
            import pwd

            home = pwd.getpwuid(os.getuid()).pw_dir
        except (ImportError, KeyError, OSError):
            home = None
    return home if home and os.path.isabs(home) else None


def build_directory():
    """The cache folder for compiled libraries (see the module docstring), an absolute path.

    Raises
    ------
    CacheError
        Outside a checkout, without ``VRPGUIDE_BUILD_DIR``, an absolute
        ``XDG_CACHE_HOME`` or an absolute home folder.
    """
    if os.environ.get("VRPGUIDE_BUILD_DIR"):
        return pathlib.Path(os.path.abspath(os.environ["VRPGUIDE_BUILD_DIR"]))
    root = _source_checkout()
    if root is not None:
        return root / ".build"
    cache = os.environ.get("XDG_CACHE_HOME", "")
    if os.path.isabs(cache):
        return pathlib.Path(cache) / "vrpguide"
    home = _home_folder()
    if home is None:
        raise CacheError(
            "no cache folder: HOME is empty or unset (and XDG_CACHE_HOME and VRPGUIDE_BUILD_DIR are not set)"
        )
    return pathlib.Path(home) / ".cache" / "vrpguide"


def _compiler_search():
    """``(command, None)``, or ``(None, what was tried)``: ``$CC`` (which may carry arguments), else cc or gcc."""
    candidate = os.environ.get("CC", "").strip()
    if candidate:
        try:
            words = shlex.split(candidate)
        except ValueError as error:
            return None, f"no C compiler: CC={candidate!r} cannot be split into words ({error})"
        if shutil.which(words[0]) is None:
            return (
                None,
                f"no C compiler: CC={candidate!r} names {words[0]!r}, not an executable file or a command on PATH",
            )
        return candidate, None
    for name in ("cc", "gcc"):
        if shutil.which(name):
            return name, None
    return None, "no C compiler found: CC is not set and neither cc nor gcc is on PATH (install gcc or set CC)"


def find_compiler():
    """The C compiler command (``$CC``, which may carry arguments, or ``cc``/``gcc`` on PATH), or None."""
    return _compiler_search()[0]


def unsafe_math_flag(compiler):
    """The first option of the command ``compiler`` that breaks IEEE 754 arithmetic, or None.

    See :data:`UNSAFE_MATH_FLAGS`.  A response file (``@file``) counts as unsafe: its options cannot be
    checked here.
    """
    words = shlex.split(compiler)
    for k, word in enumerate(words[1:], start=1):
        if word in UNSAFE_MATH_FLAGS or word.startswith("@"):
            return word
        if word.startswith("-fdenormal-fp-math") and word.split("=", 1)[-1] not in ("ieee", "ieee,ieee"):
            return word
        following = words[k + 1] if k + 1 < len(words) else ""
        if word in ("-fp-model", "/fp:fast") and (word == "/fp:fast" or following.startswith("fast")):
            return f"{word} {following}".strip()
    return None


def check_compiler(compiler):
    """Raise :class:`BuildError` if the command ``compiler`` asks for arithmetic that is not IEEE 754."""
    try:
        flag = unsafe_math_flag(compiler)
    except ValueError as error:
        raise BuildError(f"the compiler command {compiler!r} cannot be split into words ({error})") from None
    if flag is not None:
        raise BuildError(
            f"the compiler command {compiler!r} (CC) asks for {flag}, which breaks IEEE 754 arithmetic: NaN checks "
            f"are compiled away and subnormals flushed to zero for the whole process; remove it"
        )


@functools.cache
def _compiler_identity(compiler):
    try:
        result = subprocess.run(
            [*shlex.split(compiler), "--version"], capture_output=True, text=True, check=False, timeout=60
        )
    except (OSError, subprocess.SubprocessError):
        return ""
    return (result.stdout.splitlines() or [""])[0]


def build_flags(fused=False):
    """The compiler flags of a build: :data:`FLAGS`, then :data:`FUSED_FLAGS` when ``fused``."""
    return FLAGS + FUSED_FLAGS if fused else FLAGS


@functools.cache
def _native_target(compiler):
    """What ``-march=native`` means for ``compiler`` on this machine (its ``-m`` options), for the cache key."""
    command = [*shlex.split(compiler), "-march=native", "-###", "-x", "c", "-c", os.devnull, "-o", os.devnull]
    try:
        result = subprocess.run(command, capture_output=True, text=True, check=False, timeout=60)
    except (OSError, subprocess.SubprocessError):
        return ""
    words = " ".join(line for line in result.stderr.splitlines() if "-march" in line or "target-cpu" in line)
    return " ".join(w for w in shlex.split(words) if w.startswith(("-m", "+", "-target")) or "=" in w)


def library_hash(sources, compiler, fused=False):
    """Hash of the sources, the check unit, the flags (with what -march=native means here), the compiler (hex)."""
    digest = hashlib.sha256()
    for name, text in sorted(sources.items()):
        digest.update(name.encode() + b"\0" + text.encode() + b"\0")
    digest.update(CHECK_SOURCE.encode() + b"\0")
    flags = " ".join(build_flags(fused)) + (" " + _native_target(compiler) if fused else "")
    digest.update(flags.encode() + b"\0" + compiler.encode() + b"\0" + _compiler_identity(compiler).encode())
    return digest.hexdigest()[:20]


def library_digest(key, path):
    """SHA-256 (32 hex digits) of the build key and the bytes of the file at ``path``."""
    digest = hashlib.sha256(key.encode() + b"\0")
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()[:32]


def verify(path):
    """Why the cached library at ``path`` must not be opened (a sentence), or None when its digest holds."""
    path = pathlib.Path(path)
    match = LIBRARY_NAME.fullmatch(path.name)
    if match is None:
        return "its name is not libvrpguide-<key>-<digest>.so"
    try:
        size = path.stat().st_size
        if size == 0:
            return "the file is empty"
        if library_digest(match["key"], path) != match["digest"]:
            return f"its {size} bytes do not match the digest written when it was built"
    except OSError as error:
        return f"it cannot be read ({error.strerror or error})"
    return None


def _cached(directory, key):
    """The verified cached library for ``key`` in ``directory``, or None; damaged ones are removed (with a notice)."""
    try:
        candidates = sorted(directory.glob(f"libvrpguide-{key}-*.so"))
    except OSError:
        return None
    for candidate in candidates:
        problem = verify(candidate)
        if problem is None:
            return candidate
        _notice(f"the cached library {candidate} is damaged ({problem}); removing it and rebuilding")
        with contextlib.suppress(OSError):
            candidate.unlink()
    return None


def _lock_is_free(lock_path):
    """True when no living process holds the lock of a build folder (the kernel frees a killed process's locks)."""
    with open(lock_path, "a") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            return False
        fcntl.flock(lock, fcntl.LOCK_UN)
        return True


def remove_stale_builds(directory):
    """Remove the ``build-*`` folders of builds that no longer run (killed); returns how many were removed.

    A running build holds the lock of its folder's lock file from before the
    file appears until the folder is removed, so a folder whose lock is free
    belongs to a killed build and goes at once; a folder without a lock file
    (an older version's, or killed within microseconds of its creation) goes
    when older than :data:`STALE_UNLOCKED_BUILD_S`, as does every folder where
    file locks do not exist.
    """
    removed = 0
    now = time.time()
    try:
        folders = [f for f in pathlib.Path(directory).glob("build-*") if f.is_dir()]
    except OSError:
        return 0
    for folder in folders:
        lock = folder / LOCK_FILE
        try:
            if fcntl is not None and lock.exists():
                stale = _lock_is_free(lock)
            else:
                stale = now - folder.stat().st_mtime > STALE_UNLOCKED_BUILD_S
        except OSError:
            continue
        if stale:
            shutil.rmtree(folder, ignore_errors=True)
            removed += not folder.exists()
    return removed


@contextlib.contextmanager
def _build_folder(directory, key):
    """A fresh ``build-<key>-*`` folder in ``directory`` and its lock file, locked while the build runs.

    The lock file is locked under a temporary name and then renamed, so that a
    visible lock file is always held by its living builder.  The folder is
    removed afterwards.
    """
    work = pathlib.Path(tempfile.mkdtemp(prefix=f"build-{key}-", dir=directory))
    try:
        with open(work / f"{LOCK_FILE}-new", "w") as lock:
            if fcntl is not None:
                fcntl.flock(lock, fcntl.LOCK_EX)
            os.replace(work / f"{LOCK_FILE}-new", work / LOCK_FILE)
            yield work, lock
    finally:
        shutil.rmtree(work, ignore_errors=True)


def _compile(command, work, lock):
    """Run the compiler in ``work``; it inherits the folder's lock, so a compiler left by a killed build keeps it."""
    try:
        result = subprocess.run(
            command,
            cwd=work,
            capture_output=True,
            text=True,
            check=False,
            timeout=COMPILE_TIMEOUT_S,
            pass_fds=(lock.fileno(),),
        )
    except (OSError, subprocess.SubprocessError) as error:
        raise BuildError(f"{' '.join(command)} could not run: {error}") from None
    if result.returncode != 0:
        raise BuildError(f"{' '.join(command)} failed:\n{result.stderr}")


def build(sources, directory=None, compiler=None, title="a vrpguide library", keep=True, fused=False):
    """Compile ``sources`` (``{file name: text}``) into a cached, verified shared library; returns its path.

    A verified library of the same key in ``directory`` is reused; a damaged
    one is removed and rebuilt; so are the folders of killed builds.  Safe when several processes or threads build
    at once: each compiles in its own locked folder and the result is moved
    into place by one atomic rename.  A one-line notice on stderr names the
    compile while it runs (``keep=False``: the folder is a private one,
    removed by the caller).  ``fused=True`` adds :data:`FUSED_FLAGS`.

    Raises
    ------
    BuildError
        No compiler, a compiler command that breaks IEEE 754 arithmetic, or a failed compile.
    CacheError
        ``directory`` (default :func:`build_directory`) cannot be created, read or written.
    """
    if compiler is None:
        compiler, reason = _compiler_search()
        if compiler is None:
            raise BuildError(reason)
    check_compiler(compiler)
    directory = pathlib.Path(directory) if directory is not None else build_directory()
    key = library_hash(sources, compiler, fused)
    remove_stale_builds(directory)
    found = _cached(directory, key)
    if found is not None:
        return found
    try:
        directory.mkdir(parents=True, exist_ok=True)
        with _build_folder(directory, key) as (work, lock):
            for name, text in sources.items():
                (work / name).write_text(text, encoding="utf-8", newline="\n")
            (work / CHECK_FILE).write_text(CHECK_SOURCE.replace("@KEY@", key), encoding="utf-8", newline="\n")
            units = sorted(n for n in [*sources, CHECK_FILE] if n.endswith(".c"))
            command = [*shlex.split(compiler), *build_flags(fused), "-o", "library.so", *units, "-lm"]
            where = f"then cached in {directory}" if keep else "in a private folder, not kept"
            _notice(f"compiling {title} with {compiler} (first use: a few seconds, {where})")
            _compile(command, work, lock)
            partial = work / "library.so"
            library = directory / f"libvrpguide-{key}-{library_digest(key, partial)}.so"
            os.replace(partial, library)  # atomic: no reader ever sees a partial file
    except OSError as error:
        raise CacheError(f"the cache folder {directory} cannot be used ({error.strerror or error})") from None
    remove_stale_builds(directory)  # also those whose orphaned compiler ran until now
    return library


def _subnormals_kept():
    """True when this thread's arithmetic keeps subnormals (no flush-to-zero, no denormals-are-zero)."""
    tiny = sys.float_info.min
    smallest = 5e-324
    return tiny / 2 > 0 and smallest * 1.0 > 0


def _restore_default_floating_point():
    """Reset this thread's floating-point environment to the C default (``fesetenv(FE_DFL_ENV)``, glibc)."""
    name = ctypes.util.find_library("m")
    if name is None:
        return False
    libm = ctypes.CDLL(name)
    libm.fesetenv.argtypes = [ctypes.c_void_p]
    return libm.fesetenv(ctypes.c_void_p(-1)) == 0  # glibc's FE_DFL_ENV is ((const fenv_t *) -1)


def _open_checked(path):
    """The ctypes handle of the verified library at ``path`` after its identity and IEEE self-test pass."""
    path = pathlib.Path(path)
    problem = verify(path)
    if problem is not None:
        raise LibraryError(f"{path} is not opened: {problem}")
    key = LIBRARY_NAME.fullmatch(path.name)["key"]
    kept_before = _subnormals_kept()
    try:
        handle = ctypes.CDLL(str(path))
    except OSError as error:
        raise LibraryError(f"{path} cannot be opened ({error})") from None
    if kept_before and not _subnormals_kept():
        restored = _restore_default_floating_point()
        raise LibraryError(
            f"opening {path} switched the process to flush-to-zero (a fast-math build); "
            + ("the default mode was restored" if restored else "restart Python")
        )
    try:
        identity = handle.vrpguide_build_key
        self_test = handle.vrpguide_ieee_self_test
    except AttributeError:
        raise LibraryError(f"{path} has no build check (vrpguide_build_key): not built by this vrpguide") from None
    identity.restype = ctypes.c_char_p
    identity.argtypes = []
    if identity() != key.encode():
        raise LibraryError(f"{path} was built for other sources ({identity()!r}, expected {key!r})")
    self_test.restype = ctypes.c_int
    self_test.argtypes = [ctypes.c_double, ctypes.c_double, ctypes.c_double]
    failed = self_test(float("nan"), float("inf"), sys.float_info.min)
    if failed:
        problems = ", ".join(text for bit, text in SELF_TEST_FAILURES.items() if failed & bit)
        raise LibraryError(f"{path} failed its IEEE 754 self-test: {problems}")
    return handle


def _checked(array, name, size, dtype=np.float64, writeable=False):
    """``array`` if it is an aligned, C-contiguous ``dtype`` array of ``size`` entries (writeable if asked).

    Else a ValueError naming ``name`` and what is wrong.
    """
    dtype = np.dtype(dtype)
    if not isinstance(array, np.ndarray) or array.dtype != dtype or not array.flags.c_contiguous:
        raise ValueError(f"{name} must be a C-contiguous numpy array of {dtype.name} (native byte order)")
    if not array.flags.aligned:
        raise ValueError(f"{name} must be an aligned numpy array of {dtype.name}")
    if array.size != size:
        raise ValueError(f"{name} must hold {size} entries, got {array.size}")
    if writeable and not array.flags.writeable:
        raise ValueError(f"{name} is read-only, but C writes into it: pass a writeable array")
    return array


def _extent(array):
    """``(first, end)`` byte addresses spanned by ``array`` (``np.may_share_memory``'s bounds)."""
    start = array.__array_interface__["data"][0]
    if array.flags.c_contiguous:
        return start, start + array.nbytes
    low = start + sum((size - 1) * stride for size, stride in zip(array.shape, array.strides) if stride < 0)
    high = start + sum((size - 1) * stride for size, stride in zip(array.shape, array.strides) if stride > 0)
    return low, high + array.itemsize


def _separate(outputs, inputs):
    """ValueError unless every array of ``outputs`` (``{name: array}``) shares no memory with any other array.

    Memory is shared when the arrays' address ranges overlap (the bounds ``np.may_share_memory`` compares).
    """
    spans = {name: _extent(a) for name, a in {**outputs, **inputs}.items() if a is not None and a.nbytes}
    named = [name for name, a in outputs.items() if name in spans]
    others = [name for name in inputs if name in spans]
    for k, name in enumerate(named):
        low, high = spans[name]
        for other in named[k + 1 :] + others:
            other_low, other_high = spans[other]
            if low < other_high and other_low < high:
                raise ValueError(f"{name} and {other} share memory; C reads and writes them in one call")


class CompiledFunction:
    """A generated function in a loaded library, called through ctypes with preallocated buffers."""

    def __init__(self, library, name):
        self.name = name
        self._function = getattr(library, name)
        self._function.restype = ctypes.c_int
        self._function.argtypes = [
            ctypes.POINTER(REAL_POINTER),
            ctypes.POINTER(REAL_POINTER),
            INT_POINTER,
            REAL_POINTER,
            ctypes.c_int,
        ]
        count = getattr(library, f"{name}_n_in")
        count.restype = CASADI_INT
        self.n_in = int(count())
        count = getattr(library, f"{name}_n_out")
        count.restype = CASADI_INT
        self.n_out = int(count())
        self.names_in = [self._name(library, f"{name}_name_in", k) for k in range(self.n_in)]
        self.names_out = [self._name(library, f"{name}_name_out", k) for k in range(self.n_out)]
        self.shape_in = [self._shape(library, f"{name}_sparsity_in", k) for k in range(self.n_in)]
        self.shape_out = [self._shape(library, f"{name}_sparsity_out", k) for k in range(self.n_out)]
        sizes = [CASADI_INT() for _ in range(4)]
        getattr(library, f"{name}_work")(*[ctypes.byref(s) for s in sizes])
        self.sz_arg, self.sz_res, self.sz_iw, self.sz_w = (int(s.value) for s in sizes)

    @staticmethod
    def _name(library, symbol, k):
        query = getattr(library, symbol, None)
        if query is None:
            return str(k)
        query.restype = ctypes.c_char_p
        query.argtypes = [CASADI_INT]
        text = query(k)
        return text.decode() if text else str(k)

    @staticmethod
    def _shape(library, symbol, k):
        query = getattr(library, symbol)
        query.restype = INT_POINTER
        query.argtypes = [CASADI_INT]
        pattern = query(k)
        rows, cols = int(pattern[0]), int(pattern[1])
        # CasADi's compressed column storage: [rows, cols, colind..., row...], or [rows, cols, 1] when dense
        # (a real colind always starts with 0).
        dense = int(pattern[2]) == 1 or int(pattern[2 + cols]) == rows * cols
        if not dense:
            raise ValueError(f"{symbol}({k}) is sparse; only dense inputs and outputs are supported")
        return rows, cols

    def bind(self, inputs, outputs):
        """A zero-argument callable evaluating into ``outputs`` from ``inputs``.

        ``inputs`` and ``outputs`` are float64, aligned, C-contiguous arrays of
        the function's sizes, in CasADi's column-major order; the outputs
        writeable and sharing no memory with any other argument (all checked,
        since C trusts them: ValueError otherwise).  The inputs are never
        written.  The callable keeps them alive.  Every binding has its own
        pointer arrays and work buffers, so bindings never write into each
        other's arrays and can run in different threads.
        """
        inputs, outputs = list(inputs), list(outputs)
        sizes_in = [r * c for r, c in self.shape_in]
        sizes_out = [r * c for r, c in self.shape_out]
        if len(inputs) != self.n_in or len(outputs) != self.n_out:
            raise ValueError(f"{self.name} takes {self.n_in} inputs and {self.n_out} outputs")
        for k, array in enumerate(inputs):
            _checked(array, f"{self.name} input {k} ({self.names_in[k]})", sizes_in[k])
        for k, array in enumerate(outputs):
            _checked(array, f"{self.name} output {k} ({self.names_out[k]})", sizes_out[k], writeable=True)
        _separate(
            {f"output {k} ({self.names_out[k]})": a for k, a in enumerate(outputs)},
            {f"input {k} ({self.names_in[k]})": a for k, a in enumerate(inputs)},
        )
        arg = (REAL_POINTER * max(self.sz_arg, self.n_in))()
        res = (REAL_POINTER * max(self.sz_res, self.n_out))()
        for k, array in enumerate(inputs):
            arg[k] = array.ctypes.data_as(REAL_POINTER)
        for k, array in enumerate(outputs):
            res[k] = array.ctypes.data_as(REAL_POINTER)
        iw_buffer = np.zeros(max(self.sz_iw, 1), dtype=np.int64)
        w_buffer = np.zeros(max(self.sz_w, 1))
        function, name = self._function, self.name
        iw, w = iw_buffer.ctypes.data_as(INT_POINTER), w_buffer.ctypes.data_as(REAL_POINTER)

        def evaluate():
            if function(arg, res, iw, w, 0):
                raise RuntimeError(f"{name} returned an error")

        evaluate.keep_alive = (inputs, outputs, arg, res, iw_buffer, w_buffer)
        return evaluate

    def _input(self, k, value):
        """Input ``k`` as a fresh float64 vector in CasADi's column-major order (see :meth:`__call__`)."""
        rows, cols = self.shape_in[k]
        array = np.asarray(value)
        label = f"{self.name} input {k} ({self.names_in[k]})"
        if array.dtype.kind not in "biuf":
            raise ValueError(f"{label} must hold real numbers, got dtype {array.dtype}")
        shapes = {(rows, cols)}
        if rows == 1 or cols == 1:
            shapes |= {(rows * cols,), (rows * cols, 1), (1, rows * cols)} | ({()} if rows * cols == 1 else set())
        if array.shape not in shapes:
            allowed = " or ".join(str(s) for s in sorted(shapes, key=len))
            raise ValueError(f"{label} has shape {rows}x{cols}: pass an array of shape {allowed}, got {array.shape}")
        return np.array(array.ravel(order="F"), dtype=np.float64)

    def __call__(self, *inputs):
        """Evaluate at numeric inputs; returns a list of float64 arrays shaped like the outputs.

        Each input has the function's shape ``(rows, cols)``; a column or row
        vector input also takes a 1-D array or the transposed vector.  Any other
        shape is refused (a ValueError naming both), so a ``(4, 5)`` array is
        never read as a 20-vector.  Entries are taken by index, as CasADi does:
        ``a[i, j]`` is entry ``(i, j)`` whatever the array's memory order.
        """
        if len(inputs) != self.n_in:
            raise ValueError(f"{self.name} takes {self.n_in} inputs, got {len(inputs)}")
        arrays = [self._input(k, value) for k, value in enumerate(inputs)]
        outputs = [np.zeros(r * c) for r, c in self.shape_out]
        self.bind(arrays, outputs)()
        return [out.reshape(shape, order="F") for out, shape in zip(outputs, self.shape_out)]


@dataclasses.dataclass(frozen=True)
class Chunk:
    """What one call of the time loop did: periods run, status, the non-finite quantity, the active leg, the state."""

    steps: int
    status: int
    bad_index: int
    leg: int
    state: np.ndarray


class Driver:
    """The compiled time loop ``<prefix>_simulate`` (see ``generated/<vehicle>/<prefix>_driver.h``).

    ``provenance``: which build runs it, ``{"backend": "compiled", "library", "fused", "flags"}``
    (:meth:`Library.provenance`).  A subclass runs another mission table by overriding ``symbol``,
    ``mission_name``, ``mission_argtypes``, :meth:`mission_width` and :meth:`mission_arguments`
    (:class:`vrpguide.native.curve_driver.CurveDriver`).
    """

    symbol = "simulate"  # the loop's C name after the prefix
    mission_name = "waypoints"
    mission_argtypes = (REAL_POINTER, CASADI_INT, CASADI_INT)  # the waypoints, their count, continue_after_last

    def __init__(self, library, prefix, provenance=None):
        self.prefix = prefix
        self.provenance = {"backend": "compiled", **(provenance or {})}
        self._run = getattr(library, f"{prefix}_{self.symbol}")
        self._run.restype = ctypes.c_int
        self._run.argtypes = [
            REAL_POINTER,  # x0
            REAL_POINTER,  # x_final
            REAL_POINTER,  # u
            REAL_POINTER,  # p
            REAL_POINTER,  # plant
            *self.mission_argtypes,
            CASADI_INT,  # first_leg
            CASADI_INT,  # n
            REAL_POINTER,  # states
            REAL_POINTER,  # log
            INT_POINTER,  # legs
            ctypes.c_void_p,  # reached (signed char)
            ctypes.c_void_p,  # saturated (unsigned char)
            CASADI_INT,  # saturated_offset
            CASADI_INT,  # saturated_count
            INT_POINTER,  # iw
            REAL_POINTER,  # w
            INT_POINTER,  # result
        ]
        sizes = [CASADI_INT() for _ in range(6)]
        getattr(library, f"{prefix}_{self.symbol}_sizes")(*[ctypes.byref(s) for s in sizes])
        self.state_size, self.input_size, self.log_size, self.parameter_size, self.leg_size, self.plant_size = (
            int(s.value) for s in sizes
        )
        work = [CASADI_INT(), CASADI_INT()]
        if getattr(library, f"{prefix}_{self.symbol}_work")(*[ctypes.byref(s) for s in work]):
            raise RuntimeError(f"{prefix}_{self.symbol}_work: the argument arrays are larger than compiled for")
        self.sz_iw, self.sz_w = (int(s.value) for s in work)

    def workspace(self):
        """Fresh work buffers ``(iw, w)`` for one thread."""
        return np.zeros(max(self.sz_iw, 1), dtype=np.int64), np.zeros(self.sz_w)

    def mission_width(self):
        """Entries of a row of the mission table: a waypoint's ``[x, y, z]``."""
        return 3

    def mission_arguments(self, mission, continue_after_last):
        """The C arguments of the mission table (``mission_argtypes``)."""
        return mission.ctypes.data_as(REAL_POINTER), mission.shape[0], 1 if continue_after_last else 0

    def run(
        self,
        x0,
        inputs,
        p,
        plant,
        waypoints,
        continue_after_last,
        first_leg,
        states,
        log,
        legs,
        workspace,
        reached=None,
        saturated=None,
        saturated_offset=0,
    ):
        """Run ``len(inputs)`` periods from ``x0`` along the mission ``waypoints``; returns a :class:`Chunk`.

        Read only (never written, may be read-only arrays): ``x0``
        (state_size), ``inputs`` (n, input_size), ``p`` (parameter_size),
        ``plant`` (plant_size), ``waypoints`` (count, 3); the state after the
        last period run comes back in the Chunk, a fresh array.  Written:
        ``states`` ((n, state_size) or None), ``log`` (n, log_size), ``legs``
        ((n,) int64 or None), ``reached`` ((n,) int8 or None: each period's
        end-of-leg flag from its log row), ``saturated`` ((n, m) bool or uint8,
        or None: log entries ``saturated_offset`` to ``saturated_offset + m``
        above 0.5) and the workspace.  All are aligned, C-contiguous float64
        (int64 for legs and iw), checked here since C trusts them: ValueError
        for a wrong size, dtype or order, a read-only output, or an output
        sharing memory with another argument.  The GIL is released during the
        call.
        """
        if not isinstance(inputs, np.ndarray) or inputs.ndim != 2 or inputs.shape[1] != self.input_size:
            raise ValueError(f"inputs must be a C-contiguous numpy array of float64, shape (n, {self.input_size})")
        n = inputs.shape[0]
        _checked(inputs, "inputs", n * self.input_size)
        _checked(x0, "x", self.state_size)
        _checked(p, "p", self.parameter_size)
        _checked(plant, "plant", self.plant_size)
        width = self.mission_width()
        if not isinstance(waypoints, np.ndarray) or waypoints.ndim != 2 or waypoints.shape[1] != width:
            raise ValueError(
                f"{self.mission_name} must be a C-contiguous numpy array of float64, shape (count, {width})"
            )
        _checked(waypoints, self.mission_name, waypoints.shape[0] * width)
        _checked(log, "log", n * self.log_size, writeable=True)
        if states is not None:
            _checked(states, "states", n * self.state_size, writeable=True)
        if legs is not None:
            _checked(legs, "legs", n, np.int64, writeable=True)
        if reached is not None:
            _checked(reached, "reached", n, np.int8, writeable=True)
        flags = 0
        if saturated is not None:
            if saturated.ndim != 2 or saturated.dtype not in (np.bool_, np.uint8):
                raise ValueError("saturated must be a C-contiguous (n, m) numpy array of bool or uint8")
            flags = saturated.shape[1]
            _checked(saturated, "saturated", n * flags, saturated.dtype, writeable=True)
            if not 0 <= saturated_offset <= self.log_size - flags:
                raise ValueError(
                    f"saturated entries {saturated_offset}..{saturated_offset + flags} lie outside a log row"
                )
        iw, w = workspace
        _checked(iw, "iw", max(self.sz_iw, 1), np.int64, writeable=True)
        _checked(w, "w", self.sz_w, writeable=True)
        _separate(
            {"log": log, "states": states, "legs": legs, "reached": reached, "saturated": saturated, "iw": iw, "w": w},
            {"x": x0, "inputs": inputs, "p": p, "plant": plant, self.mission_name: waypoints},
        )
        result = np.zeros(4, dtype=np.int64)
        final = np.empty(self.state_size)
        flag = self._run(
            x0.ctypes.data_as(REAL_POINTER),
            final.ctypes.data_as(REAL_POINTER),
            inputs.ctypes.data_as(REAL_POINTER),
            p.ctypes.data_as(REAL_POINTER),
            plant.ctypes.data_as(REAL_POINTER),
            *self.mission_arguments(waypoints, continue_after_last),
            int(first_leg),
            n,
            states.ctypes.data_as(REAL_POINTER) if states is not None else None,
            log.ctypes.data_as(REAL_POINTER),
            legs.ctypes.data_as(INT_POINTER) if legs is not None else None,
            reached.ctypes.data if reached is not None else None,
            saturated.ctypes.data if saturated is not None else None,
            int(saturated_offset),
            flags,
            iw.ctypes.data_as(INT_POINTER),
            w.ctypes.data_as(REAL_POINTER),
            result.ctypes.data_as(INT_POINTER),
        )
        if flag:
            raise RuntimeError(f"{self.prefix}_closed_loop_step returned an error")
        return Chunk(int(result[0]), int(result[1]), int(result[2]), int(result[3]), final)


class Library:
    """A loaded, verified library: its registry functions by name and, given the vehicle's prefix, the driver."""

    def __init__(self, path, names, prefix=None, fused=False):
        self.path = pathlib.Path(path)
        self.fused = fused  # built with FUSED_FLAGS: not bit-identical with the default build
        self.flags = build_flags(fused)
        self._cdll = _open_checked(self.path)
        try:
            self.functions = {name: CompiledFunction(self._cdll, name) for name in names}
        except AttributeError as error:
            raise LibraryError(f"{self.path} lacks a function of the registry ({error})") from None
        has_driver = prefix is not None and hasattr(self._cdll, f"{prefix}_simulate")
        self.driver = Driver(self._cdll, prefix, self.provenance()) if has_driver else None

    def __getitem__(self, name):
        return self.functions[name]

    def provenance(self):
        """``{"library", "fused", "flags"}``: which build computed a result (for metrics and manifests)."""
        return {"library": self.path.name, "fused": self.fused, "flags": " ".join(self.flags)}


def load(path, names, prefix=None, fused=False):
    """Verify and open the library at ``path`` (made by :func:`build`); bind ``names`` and ``<prefix>_simulate``.

    Raises
    ------
    LibraryError
        The file does not match its digest (it is not opened), was built for
        other sources, fails the IEEE 754 self-test, or switched the process
        to flush-to-zero when opened (the mode is restored).
    """
    return Library(path, names, prefix, fused)


@dataclasses.dataclass
class _Outcome:
    """The compiled library of a vehicle or why there is none, and whether the fallback was announced."""

    library: Library | None
    reason: str | None
    announced: bool = False


_DEFAULT_LOCK = threading.Lock()


def _first_line(error):
    lines = [line for line in str(error).splitlines() if line.strip()]
    return lines[-1][:300] if lines else type(error).__name__


def build_and_load(sources, names, prefix=None, title="a vrpguide library", compiler=None, fused=False):
    """:func:`build` then :func:`load`: from the cache, else (the cache unusable) built in a private temporary
    folder with a one-line notice.  Raises what they raise otherwise."""
    try:
        path = build(sources, None, compiler, title, fused=fused)
        return load(path, names, prefix, fused)
    except CacheError as error:
        _notice(f"{error}; building in a private temporary folder instead (set VRPGUIDE_BUILD_DIR to cache it)")
    with tempfile.TemporaryDirectory(prefix="vrpguide-") as private:
        path = build(sources, private, compiler, title, keep=False, fused=fused)
        return load(path, names, prefix, fused)  # the open library outlives its removed file


def _build_and_load(vehicle, compiler, fused):
    """The loaded library of ``vehicle``: from the cache, else built in a private temporary folder."""
    from vrpguide.native import registry

    names = [entry.name for entry in registry.entries(vehicle)]
    title = f"the {vehicle.name} library" + (" (fused)" if fused else "")
    return build_and_load(library_sources(vehicle), names, registry.prefix(vehicle), title, compiler, fused)


@functools.cache
def _default_outcome(vehicle, fused):
    compiler, reason = _compiler_search()
    if compiler is None:
        return _Outcome(None, reason)
    try:
        return _Outcome(_build_and_load(vehicle, compiler, fused), None)
    except BuildError as error:
        text = str(error)
        failed = text.splitlines()[0].endswith("failed:")
        return _Outcome(None, f"building the compiled library failed ({_first_line(error)})" if failed else text)
    except (CacheError, LibraryError, OSError) as error:
        return _Outcome(None, _first_line(error))


def default_library(vehicle, announce=True, fused=False):
    """The compiled library of ``vehicle``, built once and cached; None without one.  Never raises.

    Without a usable compiler, or when the build or the library's checks
    fail, it returns None; with ``announce`` (the default) a one-line notice
    says why and that the CasADi virtual machine is used instead (once per
    vehicle).  ``announce=False`` asks quietly (e.g. before refusing a
    compiled-only request); :func:`unavailable_reason` says why.  ``fused=True``
    is the opt-in build with :data:`FUSED_FLAGS` (see :meth:`Library.provenance`).
    """
    with _DEFAULT_LOCK:
        outcome = _default_outcome(vehicle, fused)
        if outcome.library is None and announce and not outcome.announced:
            outcome.announced = True
            _notice(f"{outcome.reason}; using the CasADi virtual machine, ~40x slower")
        return outcome.library


def unavailable_reason(vehicle, fused=False):
    """Why :func:`default_library` is None for ``vehicle`` (or None when it is available)."""
    with _DEFAULT_LOCK:
        return _default_outcome(vehicle, fused).reason
