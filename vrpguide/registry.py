"""The registry: every ``casadi.Function`` the product compiles, by exported name.

The generator (``python -m codegen``), the equality tests and the loader all
loop over :func:`entries`; nothing is listed twice.  Each entry's C goes to
``generated/vrpguide_<module>.c`` after the symbolic module it comes from.
"""

import dataclasses
import functools
import inspect

from vrpguide import autopilot, closed_loop, guidance, lyapunov, parameters, remus100


@dataclasses.dataclass(frozen=True)
class Entry:
    """One compiled function: its exported name, its source module and how to build it."""

    name: str
    module: str
    builder: object
    arguments: tuple = ()

    def build(self, layout=parameters.ParameterLayout()):
        """The ``casadi.Function`` (named ``self.name``) for the parameter layout ``layout``."""
        kwargs = dict(self.arguments)
        if "layout" in inspect.signature(self.builder).parameters:
            kwargs["layout"] = layout
        return self.builder(name=self.name, **kwargs)

    @property
    def summary(self):
        """The first paragraph of the builder's docstring (carried into the generated C)."""
        return inspect.getdoc(self.builder).split("\n\n")[0]


def entries():
    """The registry, in generation order."""
    return (
        Entry("vrpguide_remus100_xdot", "remus100", remus100.xdot_function, (("attitude", remus100.EULER),)),
        Entry(
            "vrpguide_remus100_xdot_quaternion",
            "remus100",
            remus100.xdot_function,
            (("attitude", remus100.QUATERNION),),
        ),
        Entry("vrpguide_guidance", "guidance", guidance.guidance_function),
        Entry("vrpguide_autopilot", "autopilot", autopilot.autopilot_function),
        Entry("vrpguide_lyapunov", "lyapunov", lyapunov.state_function),
        Entry("vrpguide_closed_loop_step", "closed_loop", closed_loop.step_function),
    )


STEP = "vrpguide_closed_loop_step"


@functools.cache
def functions(layout=parameters.ParameterLayout()):
    """``{name: casadi.Function}`` of every entry, built once per layout."""
    return {entry.name: entry.build(layout) for entry in entries()}
