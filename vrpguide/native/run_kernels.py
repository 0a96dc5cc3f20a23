"""The small C kernels that run beside the time loop, in one library built on first use.

They are :mod:`vrpguide.simulation.metrics_kernel` (a run's statistics) and
:mod:`vrpguide.simulation.inputs_kernel` (a run's noise and current): each does
with the GIL released what NumPy did holding it.  One library, so a first run
compiles once (a one-line notice) beside its vehicle's library; built once per
process however many threads ask at once, cached like the vehicles' libraries
(a private build where the cache cannot be used), always with the default IEEE
flags.
"""

import functools
import threading

_LOCK = threading.Lock()  # one build and one set-up of each kernel, however many threads of a batch ask at once


def library():
    """The loaded :class:`~vrpguide.native.compiled.Library` of the kernels, or None where none can be built."""
    with _LOCK:
        return _library()


def configured(configure):
    """``configure(library)`` (a kernel's set-up of its functions on :func:`library`), made once per process
    under the build's lock; None where the library cannot be built."""
    with _LOCK:
        return _configured(configure)


@functools.cache
def _configured(configure):
    loaded = _library()
    return None if loaded is None else configure(loaded)


@functools.cache
def _library():
    from vrpguide.native import compiled
    from vrpguide.simulation import inputs_kernel, metrics_kernel

    sources = {"vrpguide_metrics_kernel.c": metrics_kernel.SOURCE, "vrpguide_inputs_kernel.c": inputs_kernel.SOURCE}
    try:
        return compiled.build_and_load(sources, [], title="the run kernels")
    except (compiled.BuildError, compiled.CacheError, compiled.LibraryError, OSError):
        return None
