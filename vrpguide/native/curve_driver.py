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

import numpy as np

from vrpguide.native import compiled, virtual_machine

REAL_POINTER, INT_POINTER, CASADI_INT = compiled.REAL_POINTER, compiled.INT_POINTER, compiled.CASADI_INT


def _check_table(pieces, width):
    if not isinstance(pieces, np.ndarray) or pieces.ndim != 2 or pieces.shape[1] != width:
        raise ValueError(f"pieces must be a C-contiguous numpy array of float64, shape (count, {width})")
    compiled._checked(pieces, "pieces", pieces.shape[0] * width)


class CurveDriver(compiled.Driver):
    """The compiled time loop ``<prefix>_simulate_pieces`` (see the variant's ``<prefix>_driver.h``).

    :class:`vrpguide.native.compiled.Driver` with the table of pieces (``(count, piece size)``) in place
    of the waypoints; ``continue_after_last`` is not used (the extension is a row of the table).
    """

    symbol = "simulate_pieces"
    mission_name = "pieces"
    mission_argtypes = (REAL_POINTER, CASADI_INT)  # the pieces, their count

    def mission_width(self):
        """Entries of a row of the table: one piece (:data:`vrpguide.guidance.curves.PIECE_LAYOUT`)."""
        return self.leg_size

    def mission_arguments(self, mission, continue_after_last):
        """The C arguments of the table."""
        return mission.ctypes.data_as(REAL_POINTER), mission.shape[0]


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
