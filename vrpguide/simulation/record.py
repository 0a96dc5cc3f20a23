"""The memory a run writes its record into, grown chunk by chunk as the run proceeds: :class:`Rows`.

The compiled time loop writes each period's state and log row straight into
these rows, and the :class:`~vrpguide.simulation.trajectory.Trajectory` of the
run views them (no copy).  The rows live in one anonymous private memory
mapping per array: a page takes physical memory only once written, growing the
mapping (``mremap``) moves no data, and trimming it to the rows used at the end
returns the rest.  So a run's memory follows the periods it ran, not its time
limit (beside the bounded spare memory below).  Large mappings ask for
transparent huge pages, which cut the cost of the first touch of fresh memory
(its page faults) by about three here.  Where mappings cannot grow in place (no
``mremap``) a larger one is made and the rows are copied over.

Even so, the first touch of fresh memory cost a run a sixth of its time (4.5
ms of the 27 ms of a 1400 s mission here, whose record is 19 MB), so the memory
of a record nobody uses any more is written again by the next run:
:data:`SPARES` keeps it when the last array viewing it goes (up to
:data:`SPARE_LIMIT` bytes; the rest is unmapped), and a new row store takes a
spare mapping before it maps fresh memory: preferably one of rows of its own
width (the same array of an earlier run), grown in place when it is shorter,
else one of another width no more than twice the size asked for.  Rows are
therefore not zero before they are written; nothing reads them before.
"""

import mmap
import threading
import weakref

import numpy as np

GROWTH = 1.5  # capacity grows by at least this factor (few remappings for long runs)
HUGE_PAGE = 2 << 20  # bytes: mappings at least this large ask for transparent huge pages
_PRIVATE = getattr(mmap, "MAP_PRIVATE", None)
_ANONYMOUS = getattr(mmap, "MAP_ANONYMOUS", getattr(mmap, "MAP_ANON", None))


_HUGE_PAGES = getattr(mmap, "MADV_HUGEPAGE", None)
SPARE_LIMIT = 64 << 20  # bytes of released record memory kept for the next runs (three 1400 s records)
SPARE_SMALLEST = 64 << 10  # bytes: smaller mappings are cheap to map afresh, never kept


class SpareMappings:
    """Mappings whose records are gone, kept for the next rows (at most ``limit`` bytes, thread-safe).

    A record's memory is given back by a finalizer on the one buffer object
    that NumPy holds for all of its arrays: when the last of them goes, the
    mapping is spare.  It is kept while the spares stay within ``limit`` bytes,
    else unmapped.
    """

    def __init__(self, limit):
        self.limit = int(limit)
        self._free = []
        self._lock = threading.RLock()  # reentrant: a finalizer may run while this thread holds it

    @property
    def nbytes(self):
        """Bytes of the spare mappings."""
        with self._lock:
            return sum(len(memory) for _, memory in self._free)

    def take(self, size, width):
        """A spare mapping (no longer spare) for ``size`` bytes of rows of ``width`` bytes, or None.

        Of the spares of rows of ``width`` bytes, the largest up to four times ``size`` (it may be shorter:
        the caller grows it); else the smallest of another width between ``size`` and twice ``size``.
        """
        with self._lock:
            own = [entry for entry in self._free if entry[0] == width and len(entry[1]) <= 4 * size]
            other = [entry for entry in self._free if size <= len(entry[1]) <= 2 * size]
            if not own and not other:
                return None
            entry = max(own, key=lambda e: len(e[1])) if own else min(other, key=lambda e: len(e[1]))
            self._free.remove(entry)
            return entry[1]

    def give(self, memory, width):
        """Keep ``memory`` (rows of ``width`` bytes) for the next rows, or unmap it when the spares are full;
        memory that something still views is left alone (never handed out twice)."""
        try:
            memory.resize(len(memory))  # refused while a buffer of it is exported
        except (BufferError, OSError, SystemError, TypeError, ValueError):
            return
        with self._lock:
            if len(memory) >= SPARE_SMALLEST and self.nbytes + len(memory) <= self.limit:
                self._free.append((width, memory))
                return
        memory.close()

    def lend(self, memory, width, array):
        """Give ``memory`` back to the spares once ``array`` (a view of it) and every array over it are gone.

        The finalizer sits on the buffer object NumPy holds for all the arrays over ``memory`` (a memoryview);
        where NumPy holds the mapping itself, nothing is lent (the mapping is unmapped when they go).
        """
        while isinstance(array, np.ndarray):
            array = array.base
        if isinstance(array, memoryview):
            weakref.finalize(array, self.give, memory, width).atexit = False


SPARES = SpareMappings(SPARE_LIMIT)  # the process's spare record memory (a cache: it changes no result)


def _mapping(size):
    """An anonymous, private, zero-filled mapping of ``size`` bytes (a plain anonymous one where that is all)."""
    if _PRIVATE is not None and _ANONYMOUS is not None:
        memory = mmap.mmap(-1, size, flags=_PRIVATE | _ANONYMOUS)
    else:
        memory = mmap.mmap(-1, size)
    _prefer_huge_pages(memory)
    return memory


def _prefer_huge_pages(memory):
    """Ask for transparent huge pages where the system has them (a run's first touch of its rows then costs a
    fraction of the page faults); without them nothing changes."""
    if _HUGE_PAGES is not None and len(memory) >= HUGE_PAGE:
        try:
            memory.madvise(_HUGE_PAGES)
        except (OSError, ValueError):
            pass


def _grown(memory, size):
    """True once ``memory`` is remapped to ``size`` bytes in place (``mremap``: no data moves); False where
    that is refused (a view still holds it, or no ``mremap``), the mapping unchanged."""
    try:
        memory.resize(size)
    except (BufferError, OSError, SystemError, TypeError, ValueError):
        return False
    _prefer_huge_pages(memory)
    return True


class Rows:
    """Rows of ``width`` entries of ``dtype`` (``width=None``: single entries, a 1-D array), grown on demand.

    :meth:`reserve` makes room for a number of rows; :meth:`rows` is a
    writeable view of some of them for the loop to write into (drop it before
    the next :meth:`reserve`: memory with a live view cannot be remapped, and is
    then copied instead); :meth:`array` the first ``n`` rows as one array over
    the same memory, trimmed to them.  ``nbytes`` is the memory reserved.
    """

    def __init__(self, width, dtype=np.float64):
        self.width = width
        self.dtype = np.dtype(dtype)
        self.row_bytes = (1 if width is None else int(width)) * self.dtype.itemsize
        self.capacity = 0  # rows
        self._map = None

    @property
    def nbytes(self):
        """Bytes of memory reserved (pages never written take no physical memory; a spare's were written)."""
        return 0 if self._map is None else len(self._map)

    def reserve(self, rows):
        """Room for at least ``rows`` rows, keeping the rows written so far."""
        if rows > self.capacity:
            self._resize(max(int(rows), int(self.capacity * GROWTH)))

    def _resize(self, rows):
        size = max(rows * self.row_bytes, 1)
        if self._map is None:
            spare = SPARES.take(size, self.row_bytes)
            if spare is not None and len(spare) < size and not _grown(spare, size):  # its written pages stay
                spare.close()
                spare = None
            self._map = spare if spare is not None else _mapping(size)
            rows = max(rows, len(self._map) // self.row_bytes)  # a larger spare: all of it usable
        elif not _grown(self._map, size):
            # A view still holds the memory, or mappings cannot be remapped here: copy into a new one.
            old, kept = self._map, min(len(self._map), size)
            self._map = _mapping(size)
            self._map[:kept] = old[:kept]
        self.capacity = rows

    def _view(self, start, stop):
        count = (stop - start) * self.row_bytes // self.dtype.itemsize
        flat = np.frombuffer(self._map, self.dtype, count, start * self.row_bytes)
        return flat if self.width is None else flat.reshape(stop - start, self.width)

    def rows(self, start, stop):
        """A writeable view of rows ``start`` to ``stop`` (reserved before)."""
        if not 0 <= start <= stop <= self.capacity:
            raise ValueError(f"rows {start}:{stop} are outside the {self.capacity} reserved")
        if stop == start:
            return np.zeros((0,) if self.width is None else (0, self.width), self.dtype)
        return self._view(start, stop)

    def array(self, rows, trim=True, writeable=False):
        """The first ``rows`` rows as one array over this memory (read-only unless ``writeable``).

        ``trim`` returns the memory beyond them first (when no view holds it).
        Rows reserved later are not part of the array; with ``trim``, the
        memory is then this array's alone (spare again once it and every array
        over it are gone), and the next :meth:`reserve` takes a spare or a new
        mapping.
        """
        if rows > self.capacity:
            raise ValueError(f"{rows} rows asked for, {self.capacity} reserved")
        if rows == 0:
            out = np.zeros((0,) if self.width is None else (0, self.width), self.dtype)
        else:
            if trim and rows < self.capacity:
                try:
                    self._map.resize(rows * self.row_bytes)
                    self.capacity = rows
                except (BufferError, OSError, SystemError, TypeError, ValueError):
                    pass  # held by a view, or no mremap: keep the memory as it is
            out = self._view(0, rows)
            if trim:
                SPARES.lend(self._map, self.row_bytes, out)
        if trim:
            self._map, self.capacity = None, 0  # the array owns the memory now (spare again once it goes)
        out.flags.writeable = writeable
        return out
