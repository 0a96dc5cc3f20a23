"""Variants of the compiled closed loop: curved paths and quaternion attitude, generated and built on demand.

The committed library (``generated/<vehicle>/``, :mod:`vrpguide.native.registry`)
is the paper's structure: waypoint legs and Euler angles.  A :class:`Variant`
changes the structure of the step: the active leg is a curved piece
(:mod:`vrpguide.guidance.curves`), or the attitude is a unit quaternion, or
both.  Its C comes from the same symbolic builders
(:func:`vrpguide.loop.closed_loop.step_function` with ``attitude`` and
``structure``), is generated in the process (about 0.3 s), compiled once and
cached by content (:func:`vrpguide.native.compiled.build` hashes the sources,
the flags and the compiler), and loaded with its time loop: the waypoint
driver of ``templates/driver.c`` for straight legs, ``templates/curve_driver.c``
(:class:`vrpguide.native.curve_driver.CurveDriver`) for pieces.  Every path
parameter (centre, radius, climb, length, the legs' waypoints) is a runtime
value of the piece table or the waypoints, so one variant per vehicle, law,
attitude and structure serves every path of that structure.  Variants are
not committed to ``generated/``.  Both time loops write the record's reached
and saturated flags beside the log (as the committed driver does, for
:class:`vrpguide.simulation.simulate.Recording`), every engine names its build
in ``provenance``, and ``fused=True`` builds the variant with
:data:`vrpguide.native.compiled.FUSED_FLAGS` (opt-in, not bit-identical).

Exported names: ``vrpguide_<vehicle>[_<law>]_<suffix>_guidance``, ``_autopilot``,
``_closed_loop_step`` and the driver's ``_simulate`` (straight legs) or
``_simulate_pieces`` (curves), with ``<suffix>`` ``quaternion``, ``curves`` or
``curves_quaternion``.
"""

import dataclasses
import functools
import sys
import threading

from vrpguide import kinematics, vehicles
from vrpguide.guidance import curves, vrp
from vrpguide.loop import autopilot, closed_loop, settings
from vrpguide.native import c_source, compiled, curve_driver, registry

PARTS = ("guidance", "autopilot", "closed_loop")  # the generated parts of a variant, as in the registry


@dataclasses.dataclass(frozen=True)
class Variant:
    """The structure of a compiled closed loop beyond the committed one.

    ``vehicle`` (a :class:`~vrpguide.vehicles.Vehicle`), ``law`` (a VRP law,
    :data:`vrpguide.loop.closed_loop.VRP_LAWS`), ``attitude``
    (:data:`vrpguide.kinematics.ATTITUDES`, one the vehicle's model has) and the
    path ``structure`` (:data:`vrpguide.guidance.curves.STRUCTURES`), not both the
    defaults (Euler angles on straight legs: the committed library).
    """

    vehicle: vehicles.Vehicle
    law: str = "vrp"
    attitude: str = kinematics.EULER
    structure: str = curves.STRAIGHT_LEGS

    def __post_init__(self):
        closed_loop.check_law(self.law)
        kinematics.check_attitude(self.attitude)
        if self.structure not in curves.STRUCTURES:
            raise ValueError(f"path structure must be one of {curves.STRUCTURES}, got {self.structure!r}")
        if self.is_default:
            raise ValueError("Euler angles on straight legs is the committed library, not a variant")
        if not closed_loop.is_vrp_law(self.law):
            raise ValueError(
                f"law {self.law!r}: the {self.law} law runs on straight legs with Euler angles only; curved paths "
                f"and quaternion attitude need law one of {', '.join(closed_loop.VRP_LAWS)}"
            )
        if self.attitude not in self.vehicle.attitudes:
            raise ValueError(
                f"the {self.vehicle.title} model has no {self.attitude} attitude (it supports "
                f"{', '.join(self.vehicle.attitudes)})"
            )

    @property
    def is_default(self):
        return self.attitude == kinematics.EULER and self.structure == curves.STRAIGHT_LEGS

    @property
    def suffix(self):
        """``quaternion``, ``curves`` or ``curves_quaternion``."""
        words = [w for w, on in (("curves", self.structure == curves.CURVES),
                                 ("quaternion", self.attitude == kinematics.QUATERNION)) if on]  # fmt: skip
        return "_".join(words)

    @property
    def prefix(self):
        """The prefix of the variant's exported symbols."""
        return f"{registry.driver_prefix(self.vehicle, self.law)}_{self.suffix}"

    @property
    def step_name(self):
        return f"{self.prefix}_closed_loop_step"

    @property
    def title(self):
        return f"the {self.vehicle.name} {self.law} {self.suffix.replace('_', ' + ')} library"


def _options(variant):
    return {
        "sideslip_compensation": variant.law == "vrp_sideslip",
        "attitude": variant.attitude,
        "structure": variant.structure,
    }


@functools.cache
def functions(variant):
    """``{name: casadi.Function}`` of the variant: guidance, autopilot and closed-loop step."""
    layout = settings.parameter_layout(variant.vehicle)
    options = _options(variant)
    return {
        f"{variant.prefix}_guidance": vrp.guidance_function(
            variant.vehicle, layout, name=f"{variant.prefix}_guidance", **options
        ),
        f"{variant.prefix}_autopilot": autopilot.autopilot_function(
            variant.vehicle, layout, name=f"{variant.prefix}_autopilot", **options
        ),
        variant.step_name: closed_loop.step_function(
            variant.vehicle,
            layout,
            name=variant.step_name,
            law=variant.law,
            attitude=variant.attitude,
            structure=variant.structure,
        ),  # fmt: skip
    }


SOURCES = {
    "guidance": "vrpguide/guidance/vrp.py",
    "autopilot": "vrpguide/loop/autopilot.py",
    "closed_loop": "vrpguide/loop/closed_loop.py",
}
SUMMARIES = {
    "guidance": "The guidance law on the active {leg} ({attitude}): nu_c (eq. 14), nu_c_dot, the track errors.",
    "autopilot": "One sampling period of the on-board autopilot on the active {leg} ({attitude}).",
    "closed_loop": "One period of the closed loop on the active {leg}, autopilot and vehicle ({attitude}; RK4).",
}


def layout_header(variant):
    """``<prefix>_layout.h``: the layouts of the variant's vectors (the vehicle's other layouts are the same)."""
    leg = vrp.leg_layout(variant.structure)
    sections = [
        ("STATE", variant.vehicle.layout(variant.attitude)),
        ("LEG", leg),
        ("CONTROLLER", vrp.controller_layout()),
        ("PARAMETERS", settings.parameter_layout(variant.vehicle)),
        ("CLOSED_LOOP_STATE", closed_loop.state_layout(variant.vehicle, variant.law, variant.attitude)),
        ("STEP_INPUT", closed_loop.INPUT_LAYOUT),
        ("CLOSED_LOOP_LOG", closed_loop.log_layout(variant.vehicle, variant.law)),
    ]
    lines = []
    for name, layout in sections:
        lines += layout.c_definitions(f"{variant.prefix}_{name}") + [""]
    lines.append('#include "vrpguide_status.h" /* the status codes of the autopilot and the closed-loop step */')
    stem = f"{variant.prefix}_layout"
    summary = [(stem, f"The layouts of the vectors of {variant.title}, with units (0-based offsets).")]
    return {f"{stem}.h": c_source.preamble("vrpguide/layouts.py", summary) + c_source.guarded(f"{stem}.h",
                                                                                         "\n".join(lines))}  # fmt: skip


def curve_driver_source(variant, step):
    """``<prefix>_driver.c/.h``: the time loop along a table of pieces around the step ``step``."""
    base = variant.prefix
    summary = (
        f"{base}_simulate_pieces",
        f"runs periods of {step.name()} in a loop along a curved path given as a table of\n"
        "pieces, feeding them one by one, logging each period, and stops at the end of the\n"
        "path, on divergence, on invalid input, outside the model's domain or at the first\n"
        "non-finite value.",
    )
    log = closed_loop.log_layout(variant.vehicle, variant.law)
    return c_source.driver_files(step, log, base, "curve_driver", curves.PIECE_LAYOUT.size, summary)


@functools.cache
def sources(variant):
    """``{file name: text}`` of the variant's library, in a fixed order (deterministic, like ``generated/``)."""
    built = functions(variant)
    leg = "piece" if variant.structure == curves.CURVES else "leg"
    files = {}
    for part, name in zip(PARTS, built):
        summary = SUMMARIES[part].format(leg=leg, attitude=variant.attitude)
        files.update(c_source.part_source(f"{variant.prefix}_{part}", SOURCES[part], [built[name]], [(name, summary)]))
    files.update(layout_header(variant))
    files.update(c_source.status_header())
    step = built[variant.step_name]
    if variant.structure == curves.CURVES:
        files.update(curve_driver_source(variant, step))
    else:
        files.update(c_source.mission_source())
        files.update(c_source.driver_source(variant.vehicle, step, variant.law, prefix=variant.prefix))
    return dict(sorted(files.items()))


@dataclasses.dataclass(frozen=True)
class VariantLibrary:
    """A loaded variant library: its functions by name and its time loop (``driver``)."""

    variant: Variant
    library: compiled.Library
    driver: object

    def __getitem__(self, name):
        return self.library[name]


@dataclasses.dataclass
class _Outcome:
    library: VariantLibrary | None
    reason: str | None
    announced: bool = False


_LOCK = threading.Lock()


def _build_and_load(variant, compiler, title, fused):
    """The variant's library from the cache, else built (privately when the cache is unusable), with its driver."""
    names = list(functions(variant))
    curved = variant.structure == curves.CURVES
    library = compiled.build_and_load(
        sources(variant), names, None if curved else variant.prefix, title, compiler, fused
    )
    driver = curve_driver.CurveDriver(library._cdll, variant.prefix, library.provenance()) if curved else library.driver
    return VariantLibrary(variant, library, driver)


@functools.cache
def _outcome(variant, fused):
    compiler, reason = compiled._compiler_search()
    if compiler is None:
        return _Outcome(None, reason)
    title = variant.title + (" (fused)" if fused else "")
    try:
        return _Outcome(_build_and_load(variant, compiler, title, fused), None)
    except (compiled.BuildError, compiled.CacheError, compiled.LibraryError, OSError) as error:
        return _Outcome(None, f"building {title} failed ({compiled._first_line(error)})")


def library(variant, announce=True, fused=False):
    """The compiled library of ``variant``, built once and cached by content; None without one (never raises).

    Without a usable compiler, or when the build fails, a one-line notice
    (with ``announce``) says why and that the CasADi virtual machine is used.
    ``fused=True`` is the opt-in build with :data:`vrpguide.native.compiled.FUSED_FLAGS`
    (not bit-identical with the default build).
    """
    with _LOCK:
        outcome = _outcome(variant, bool(fused))
        if outcome.library is None and announce and not outcome.announced:
            outcome.announced = True
            print(f"vrpguide: {outcome.reason}; using the CasADi virtual machine, ~10x slower", file=sys.stderr)
        return outcome.library


def unavailable_reason(variant, fused=False):
    """Why :func:`library` is None for ``variant`` (None when it is available)."""
    with _LOCK:
        return _outcome(variant, bool(fused)).reason


@functools.cache
def engine(vehicle, backend="auto", law="vrp", attitude=kinematics.EULER, structure=curves.STRAIGHT_LEGS, fused=False):
    """The time loop of the variant for ``backend`` (``"compiled"``, ``"vm"`` or ``"auto"``), as
    :func:`vrpguide.simulation.simulate.engine` gives for the committed library: ``fused=True`` runs the
    variant's fused-multiply-add build (compiled backends only), and the engine's ``provenance`` names its
    build."""
    from vrpguide.simulation import simulate

    if backend not in simulate.BACKENDS:
        raise ValueError(f"backend must be one of {simulate.BACKENDS}, got {backend!r}")
    variant = Variant(vehicle, law, attitude, structure)
    fused = bool(fused)
    if fused and backend == "vm":
        raise ValueError("fused=True needs the compiled backend ('auto' or 'compiled'), not 'vm'")
    if backend in ("auto", "compiled"):
        loaded = library(variant, announce=backend == "auto" and not fused, fused=fused)
        if loaded is not None:
            return loaded.driver
        if backend == "compiled" or fused:
            reason = unavailable_reason(variant, fused)
            raise RuntimeError(f"backend 'compiled'{' (fused)' if fused else ''} is not available: {reason}")
    step = functions(variant)[variant.step_name]
    log = closed_loop.log_layout(vehicle, law)
    if structure == curves.CURVES:
        return curve_driver.VirtualMachineEngine(step, log)
    return simulate.VirtualMachineEngine(step, log)
