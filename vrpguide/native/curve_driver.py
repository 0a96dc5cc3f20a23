"""The time loop along a curved path: the compiled ``<prefix>_simulate_pieces`` and its Python twin.

A curved path's mission is its table of pieces
(:meth:`vrpguide.guidance.curves.CurvedPath.pieces`, one row of
:data:`vrpguide.guidance.curves.PIECE_LAYOUT` per piece, the extension
included when the run goes on past the end).  The mission manager feeds row
``k`` to the closed-loop step as its ``leg`` input and moves to row ``k + 1``
after a period whose log reports the end of the piece reached (the particle at
the piece's length), as the waypoint driver does with legs.  Both classes here
have the interface of :class:`vrpguide.native.compiled.Driver` (``run`` with
the same arguments, the table in place of the waypoints; the extension is a
row of the table, so ``continue_after_last`` is not used), so the simulator's
chunked loop runs them unchanged.
"""

import ctypes

import numpy as np

from vrpguide.native import compiled, virtual_machine

REAL_POINTER, INT_POINTER, CASADI_INT = compiled.REAL_POINTER, compiled.INT_POINTER, compiled.CASADI_INT


def _check_table(pieces, width):
    if not isinstance(pieces, np.ndarray) or pieces.ndim != 2 or pieces.shape[1] != width:
        raise ValueError(f"pieces must be a C-contiguous numpy array of float64, shape (count, {width})")
    compiled._checked(pieces, "pieces", pieces.shape[0] * width)


class CurveDriver:
    """The compiled time loop ``<prefix>_simulate_pieces`` (see the variant's ``<prefix>_driver.h``).

    ``provenance``: which build runs it, ``{"backend": "compiled", "library", "fused", "flags"}``
    (:meth:`vrpguide.native.compiled.Library.provenance`).
    """

    def __init__(self, library, prefix, provenance=None):
        self.prefix = prefix
        self.provenance = {"backend": "compiled", **(provenance or {})}
        self._run = getattr(library, f"{prefix}_simulate_pieces")
        self._run.restype = ctypes.c_int
        self._run.argtypes = [
            REAL_POINTER,  # x0
            REAL_POINTER,  # x_final
            REAL_POINTER,  # u
            REAL_POINTER,  # p
            REAL_POINTER,  # plant
            REAL_POINTER,  # pieces
            CASADI_INT,  # count
            CASADI_INT,  # first_piece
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
        getattr(library, f"{prefix}_simulate_pieces_sizes")(*[ctypes.byref(s) for s in sizes])
        self.state_size, self.input_size, self.log_size, self.parameter_size, self.leg_size, self.plant_size = (
            int(s.value) for s in sizes
        )
        work = [CASADI_INT(), CASADI_INT()]
        if getattr(library, f"{prefix}_simulate_pieces_work")(*[ctypes.byref(s) for s in work]):
            raise RuntimeError(f"{prefix}_simulate_pieces_work: the argument arrays are larger than compiled for")
        self.sz_iw, self.sz_w = (int(s.value) for s in work)

    def workspace(self):
        """Fresh work buffers ``(iw, w)`` for one thread."""
        return np.zeros(max(self.sz_iw, 1), dtype=np.int64), np.zeros(self.sz_w)

    def run(
        self,
        x0,
        inputs,
        p,
        plant,
        pieces,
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
        """Run ``len(inputs)`` periods from ``x0`` along the table ``pieces``; returns a ``compiled.Chunk``.

        The arrays as in :meth:`vrpguide.native.compiled.Driver.run` (``reached``
        and ``saturated`` included), with ``pieces`` ``(count, piece size)`` in
        place of the waypoints; ``continue_after_last`` is not used (the
        extension is a row of the table).
        """
        if not isinstance(inputs, np.ndarray) or inputs.ndim != 2 or inputs.shape[1] != self.input_size:
            raise ValueError(f"inputs must be a C-contiguous numpy array of float64, shape (n, {self.input_size})")
        n = inputs.shape[0]
        compiled._checked(inputs, "inputs", n * self.input_size)
        compiled._checked(x0, "x", self.state_size)
        compiled._checked(p, "p", self.parameter_size)
        compiled._checked(plant, "plant", self.plant_size)
        _check_table(pieces, self.leg_size)
        compiled._checked(log, "log", n * self.log_size, writeable=True)
        if states is not None:
            compiled._checked(states, "states", n * self.state_size, writeable=True)
        if legs is not None:
            compiled._checked(legs, "legs", n, np.int64, writeable=True)
        if reached is not None:
            compiled._checked(reached, "reached", n, np.int8, writeable=True)
        flags = 0
        if saturated is not None:
            if saturated.ndim != 2 or saturated.dtype not in (np.bool_, np.uint8):
                raise ValueError("saturated must be a C-contiguous (n, m) numpy array of bool or uint8")
            flags = saturated.shape[1]
            compiled._checked(saturated, "saturated", n * flags, saturated.dtype, writeable=True)
            if not 0 <= saturated_offset <= self.log_size - flags:
                raise ValueError(
                    f"saturated entries {saturated_offset}..{saturated_offset + flags} lie outside a log row"
                )
        iw, w = workspace
        compiled._checked(iw, "iw", max(self.sz_iw, 1), np.int64, writeable=True)
        compiled._checked(w, "w", self.sz_w, writeable=True)
        compiled._separate(
            {"log": log, "states": states, "legs": legs, "reached": reached, "saturated": saturated, "iw": iw, "w": w},
            {"x": x0, "inputs": inputs, "p": p, "plant": plant, "pieces": pieces},
        )
        result = np.zeros(4, dtype=np.int64)
        final = np.empty(self.state_size)
        flag = self._run(
            x0.ctypes.data_as(REAL_POINTER),
            final.ctypes.data_as(REAL_POINTER),
            inputs.ctypes.data_as(REAL_POINTER),
            p.ctypes.data_as(REAL_POINTER),
            plant.ctypes.data_as(REAL_POINTER),
            pieces.ctypes.data_as(REAL_POINTER),
            pieces.shape[0],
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
        return compiled.Chunk(int(result[0]), int(result[1]), int(result[2]), int(result[3]), final)


class VirtualMachineEngine(virtual_machine.VirtualMachineEngine):
    """The closed-loop step on curved pieces in the CasADi virtual machine, run exactly like :class:`CurveDriver`:
    the loop of :class:`vrpguide.native.virtual_machine.VirtualMachineEngine` with the table's rows as legs."""

    def legs_total(self, route, continue_after_last):
        """The table's rows (the extension, when the run goes on, is one of them)."""
        return route.shape[0]

    def leg(self, route, continue_after_last, index):
        """Row ``index`` of the table, None outside it."""
        return route[index] if 0 <= index < route.shape[0] else None

    def run(self, x0, inputs, p, plant, pieces, *arguments, **options):
        """The compiled loop of :class:`CurveDriver`, in Python; returns a ``compiled.Chunk``."""
        pieces = np.ascontiguousarray(pieces, dtype=float)
        _check_table(pieces, self.leg_size)
        return super().run(x0, inputs, p, plant, pieces, *arguments, **options)
