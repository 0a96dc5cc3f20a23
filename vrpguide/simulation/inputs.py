"""The per-step inputs of a run (:data:`vrpguide.loop.closed_loop.INPUT_LAYOUT`): measurement noise and the current.

Drawn from the run's seed: the measurement noise and the current from two
independent streams of ``SeedSequence(seed)``, so a seed gives the same run,
bit for bit, whatever else runs beside it.  The noise stream draws
``normal(0, position_std, (steps, 3))`` and then ``normal(0, attitude_std,
(steps, 3))`` (each only when its standard deviation is not zero); the current
stream drives the scenario's current model (its ``series``).

:func:`exogenous_inputs` draws the inputs of a whole run at once.
:class:`InputStream` gives the same values, bit for bit, piece by piece as a
run proceeds, so that their memory follows the run, not its time limit: each
source of draws that the whole-run order puts after another (the attitude
noise after every position draw, the current's second channel after its first)
starts from a copy of its generator advanced past those draws, which are drawn
and dropped (time, not memory, that grows with the limit).  The compiled
kernel of :mod:`~vrpguide.simulation.inputs_kernel` draws the rows with the GIL
released, the same values bit for bit (NumPy's own normal draws, the
recursions operation by operation), so the threads of a batch do not wait for
each other's inputs; without it (no compiler, or a current model it does not
know) every piece is drawn and computed as NumPy arrays, with no loop per step.
"""

import numpy as np

from vrpguide.loop import closed_loop
from vrpguide.simulation import current

NOISE_FIELDS = ("position_noise", "attitude_noise")
PIECE = 4096  # rows drawn and computed at once by InputStream.fill


class _WholeSeries(current.CurrentStream):
    """A current model without ``stream``: its ``series`` drawn once, handed out piece by piece."""

    def __init__(self, model, steps, step, rng):
        self.values = model.series(steps, step, rng)
        self.done = 0

    def fill(self, out):
        out[:] = self.values[self.done : self.done + out.shape[0]]
        self.done += out.shape[0]


class InputStream:
    """The inputs of a run of ``scenario`` with ``seed`` (``steps`` periods, default the time limit), in pieces.

    ``fill(out)`` writes the next ``len(out)`` rows into ``out`` (an ``(n, 9)``
    float64 array or view); the pieces joined are :func:`exogenous_inputs`, bit
    for bit.  ``pieces=False`` draws every source in the whole-run order from
    one generator per stream (no copies advanced): then a single ``fill`` of all
    ``steps`` rows is the only one allowed; ``finite`` says whether the rows of
    the last fill are all finite.  The rows are drawn by the compiled
    kernel (:mod:`~vrpguide.simulation.inputs_kernel`, the GIL released, the
    same values) where it is available and knows the current model.
    """

    def __init__(self, scenario, seed, steps=None, pieces=True):
        from vrpguide.simulation import inputs_kernel

        noise = (scenario.noise.position_std, scenario.noise.attitude_std)
        steps = scenario.steps if steps is None else int(steps)
        self._begin(noise, scenario.current, steps, scenario.settings.step, seed, pieces, inputs_kernel.kernel())

    @classmethod
    def of(cls, noise, model, steps, step, seed, pieces=True, kernel=None):
        """The stream of the noise standard deviations ``noise`` (position m, attitude rad) and the current
        ``model`` over ``steps`` periods of ``step`` s; ``kernel`` from
        :func:`~vrpguide.simulation.inputs_kernel.kernel` (None: drawn in NumPy)."""
        stream = cls.__new__(cls)
        stream._begin(noise, model, int(steps), step, seed, pieces, kernel)
        return stream

    def _begin(self, noise, model, steps, step, seed, pieces, kernel):
        from vrpguide.simulation import inputs_kernel

        self.steps, self.pieces, self.done = steps, pieces, 0
        layout = closed_loop.INPUT_LAYOUT
        streams = np.random.SeedSequence(seed).spawn(2)  # of the noise, of the current
        noise_stream, current_stream = (np.random.default_rng(s) for s in streams)
        self.noise = []  # (columns, standard deviation, generator at its first draw) of each drawn field
        self.silent = []  # the columns of the noise-free fields (zero)
        self.current_columns = layout.slice("current")
        compiled = kernel is not None and type(model) in inputs_kernel.KINDS
        drawn = 0
        for field, std in zip(NOISE_FIELDS, noise):
            if std > 0:  # no draws for noise-free fields: the current stream is independent anyway
                if compiled:  # the stream from its start again, whose first draws the kernel drops
                    generator = np.random.default_rng(streams[0]) if drawn else noise_stream
                    self.noise.append((layout.slice(field), std, generator, drawn))
                else:
                    generator = current.skipped(noise_stream, drawn) if pieces and drawn else noise_stream
                    self.noise.append((layout.slice(field), std, generator))
                drawn += 3 * steps
            else:
                self.silent.append(layout.slice(field))
        if compiled:
            handle, draws = kernel
            generators = (current_stream, np.random.default_rng(streams[1]))
            self.current = inputs_kernel.CompiledStream(
                handle, draws, steps, self.noise, self.silent, self.current_columns, model, step, generators
            )
        elif pieces and getattr(model, "stream", None) is not None:
            self.current = model.stream(steps, step, current_stream)
        else:
            self.current = _WholeSeries(model, steps, step, current_stream)
        self.compiled = compiled
        self.finite = True  # the rows of the last fill are all finite

    def fill(self, out):
        """Write the next ``out.shape[0]`` rows of inputs into ``out``."""
        from vrpguide.simulation import inputs_kernel

        count = out.shape[0]
        width = closed_loop.INPUT_LAYOUT.size
        if not isinstance(out, np.ndarray) or out.ndim != 2 or out.shape[1] != width or out.dtype != np.float64:
            got = f"{out.dtype} {out.shape}" if isinstance(out, np.ndarray) else type(out).__name__
            raise ValueError(f"inputs are written into a float64 (n, {width}) array, got {got}")
        if self.done + count > self.steps:
            raise ValueError(f"the run has {self.steps} steps of inputs; {self.done} given, {count} more asked for")
        if not self.pieces and (self.done or count != self.steps):
            raise ValueError("an InputStream with pieces=False fills all of its steps at once")
        if self.compiled:
            target = out if inputs_kernel.fillable(out) else np.empty(out.shape)
            self.finite = self.current.fill(target) == 0
            if target is not out:
                out[:] = target
            self.done += count
            return out
        for columns in self.silent:
            out[:, columns] = 0.0
        piece = count if not self.pieces else PIECE
        for start in range(0, count, piece):  # small temporaries: they stay in the cache and the heap
            rows = out[start : start + piece]
            for columns, std, generator in self.noise:
                rows[:, columns] = generator.normal(0.0, std, (rows.shape[0], 3))
            self.current.fill(rows[:, self.current_columns])
        self.finite = bool(np.isfinite(out).all())
        self.done += count
        return out


def exogenous_inputs(scenario, seed, steps=None):
    """The per-step inputs of a run (:data:`vrpguide.loop.closed_loop.INPUT_LAYOUT`), ``(steps, 9)``."""
    stream = InputStream(scenario, seed, steps, pieces=False)
    return stream.fill(np.empty((stream.steps, closed_loop.INPUT_LAYOUT.size)))
