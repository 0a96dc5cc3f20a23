"""The compiled time loop's Python twin: the closed-loop step in the CasADi virtual machine, period by period.

:class:`VirtualMachineEngine` runs a closed-loop step Function exactly as the
generated driver (``generated/<vehicle>/<prefix>_driver.h``) runs the compiled
one: the same rows written, the same statuses, the same mission manager (the
leg of each period from the waypoints, the next leg after a period whose log
reports it reached).  :class:`vrpguide.native.curve_driver.VirtualMachineEngine`
is the same loop along a curved path's table of pieces.  Both have the
interface of :class:`vrpguide.native.compiled.Driver`, so the simulator's
chunked loop runs either.
"""

import casadi as ca
import numpy as np

from vrpguide import status as statuses
from vrpguide.guidance import mission
from vrpguide.native import compiled


class VirtualMachineEngine:
    """The closed-loop step ``function`` on waypoint legs in the CasADi virtual machine; ``log_layout`` its log's."""

    def __init__(self, function, log_layout):
        self.function = function
        self.provenance = {"backend": "vm", "library": f"CasADi {ca.__version__} virtual machine", "fused": False,
                           "flags": ""}  # fmt: skip
        self.status_index = log_layout.offset("status")
        self.reached_index = log_layout.offset("reached")
        self.state_size = function.nnz_in(0)
        self.input_size = function.nnz_in(1)
        self.log_size = function.nnz_out(1)
        self.leg_size = function.nnz_in(3)

    def workspace(self):
        """The Function's buffers, bound once to numpy arrays: ``(buffer, evaluate, inputs, outputs)``."""
        buffer, evaluate = self.function.buffer()
        arrays = [np.zeros(self.function.nnz_in(k)) for k in range(self.function.n_in())]
        outputs = [np.zeros(self.state_size), np.zeros(self.log_size)]
        for k, array in enumerate(arrays):
            buffer.set_arg(k, memoryview(array))
        for k, array in enumerate(outputs):
            buffer.set_res(k, memoryview(array))
        return buffer, evaluate, arrays, outputs

    def legs_total(self, route, continue_after_last):
        """How many legs ``route`` (the waypoints) has, the extension after the last waypoint included."""
        return len(route) - 1 + (1 if continue_after_last else 0)

    def leg(self, route, continue_after_last, index):
        """The ``leg`` input of leg ``index`` (:func:`vrpguide.guidance.mission.mission_leg`), None if it has none."""
        try:
            return mission.mission_leg(route, continue_after_last, index)
        except ValueError:
            return None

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
        """The compiled driver's loop (see its header and ``compiled.Driver.run``), in Python; returns a
        ``compiled.Chunk``.  ``waypoints``: ``(n, 3)`` (NED, m), or what :meth:`leg` reads the legs from."""
        _, evaluate, (x_in, u_in, p_in, leg_in, plant_in), (x_out, row) = workspace
        p_in[:] = p
        plant_in[:] = plant
        x = np.array(x0, dtype=float)
        index, legs_total = int(first_leg), self.legs_total(waypoints, continue_after_last)
        done, code, bad = 0, statuses.RUNNING, -1
        for k in range(inputs.shape[0]):
            if states is not None:
                states[k] = x
            if legs is not None:
                legs[k] = index
            leg = self.leg(waypoints, continue_after_last, index)
            if leg is None:
                code = statuses.INVALID_INPUT
                break
            leg_in[:] = leg
            x_in[:] = x
            u_in[:] = inputs[k]
            evaluate()
            log[k] = row
            done = k + 1
            if reached is not None:
                flag = row[self.reached_index]
                reached[k] = int(flag) if -128.0 <= flag <= 127.0 else 0
            if saturated is not None:
                saturated[k] = row[saturated_offset : saturated_offset + saturated.shape[1]] > 0.5
            step_status = row[self.status_index]
            if step_status in (statuses.INVALID_INPUT, statuses.MODEL_DOMAIN):
                code = int(step_status)
                break
            nonfinite = np.flatnonzero(~np.isfinite(row))
            if nonfinite.size:
                code, bad = statuses.NON_FINITE, self.state_size + int(nonfinite[0])
                break
            nonfinite = np.flatnonzero(~np.isfinite(x_out))
            if nonfinite.size:
                code, bad = statuses.NON_FINITE, int(nonfinite[0])
                break
            x[:] = x_out
            if step_status != statuses.RUNNING:
                code = int(step_status)
                break
            if row[self.reached_index] != 0 and index + 1 < legs_total:
                index += 1
        return compiled.Chunk(done, code, bad, index, x)
