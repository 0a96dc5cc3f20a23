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
and dropped when the stream is made (time, not memory, that grows with the
limit; none for a noise-free run).  No loop runs per step: every piece is drawn
and computed as arrays.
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
    ``steps`` rows is the only one allowed.
    """

    def __init__(self, scenario, seed, steps=None, pieces=True):
        self.steps = scenario.steps if steps is None else int(steps)
        self.pieces = pieces
        self.done = 0
        layout = closed_loop.INPUT_LAYOUT
        noise_stream, current_stream = (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(2))
        self.noise = []  # (columns, standard deviation, generator at its first draw) of each drawn field
        self.silent = []  # the columns of the noise-free fields (zero)
        drawn = 0
        for field, std in zip(NOISE_FIELDS, (scenario.noise.position_std, scenario.noise.attitude_std)):
            if std > 0:  # no draws for noise-free fields: the current stream is independent anyway
                generator = current.skipped(noise_stream, drawn) if pieces and drawn else noise_stream
                self.noise.append((layout.slice(field), std, generator))
                drawn += 3 * self.steps
            else:
                self.silent.append(layout.slice(field))
        self.current_columns = layout.slice("current")
        model, h = scenario.current, scenario.settings.step
        if pieces and hasattr(model, "stream"):
            self.current = model.stream(self.steps, h, current_stream)
        else:
            self.current = _WholeSeries(model, self.steps, h, current_stream)

    def fill(self, out):
        """Write the next ``out.shape[0]`` rows of inputs into ``out``."""
        count = out.shape[0]
        if self.done + count > self.steps:
            raise ValueError(f"the run has {self.steps} steps of inputs; {self.done} given, {count} more asked for")
        if not self.pieces and (self.done or count != self.steps):
            raise ValueError("an InputStream with pieces=False fills all of its steps at once")
        for columns in self.silent:
            out[:, columns] = 0.0
        piece = count if not self.pieces else PIECE
        for start in range(0, count, piece):  # small temporaries: they stay in the cache and the heap
            rows = out[start : start + piece]
            for columns, std, generator in self.noise:
                rows[:, columns] = generator.normal(0.0, std, (rows.shape[0], 3))
            self.current.fill(rows[:, self.current_columns])
        self.done += count
        return out


def exogenous_inputs(scenario, seed, steps=None):
    """The per-step inputs of a run (:data:`vrpguide.loop.closed_loop.INPUT_LAYOUT`), ``(steps, 9)``."""
    stream = InputStream(scenario, seed, steps, pieces=False)
    return stream.fill(np.empty((stream.steps, closed_loop.INPUT_LAYOUT.size)))
