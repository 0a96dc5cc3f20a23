"""The on-board controller as a self-contained C99 package for embedded targets (``vrpguide export-c``).

:func:`package_files` writes, for one vehicle and one precision (``casadi_real``
= ``double`` or ``float``, ``casadi_int`` = ``int32_t``), the on-board part of
the loop only: path frame, guidance, inner loop, allocation (one generated
function, :func:`vrpguide.loop.autopilot.autopilot_function`) and the mission
manager (the twin of :mod:`vrpguide.guidance.mission`), with a small
hand-written API (``firmware/package/vrpguide_controller.h``), a generated
layout header, CMake and Make files, a README for firmware engineers and a
complete example ``main.c``.  Not the plant, the rate limiter or the divergence
test: those belong to the simulator.

Generated C (``vrpguide_autopilot.c``): three CasADi functions in one file,

* ``vrpguide_autopilot(x, y, p, leg) -> (ui, x_next, status, reached, log)``,
  one sampling period;
* ``vrpguide_start(y, p, leg) -> x``: the controller state that puts the
  particle abreast of the measured VRP on a leg (its projection, as
  :meth:`vrpguide.simulation.scenario.Scenario.initial_state`), ``z_int = 0``;
* ``vrpguide_check(p, leg) -> (parameters_valid, leg_valid)``: the autopilot's
  own parameter test (:func:`vrpguide.loop.autopilot.parameters_valid`) and the
  leg test of :class:`vrpguide.guidance.mission.WaypointPath` (finite, longer
  than the coincidence tolerance and than two acceptance radii, not vertical).

The package needs no heap and has no writable globals (only ``static const``
tables), and calls only ``<math.h>`` functions.

**Float code.**  CasADi 3.8.2 with ``casadi_real = float`` still calls the
double functions (``sin``, ``sqrt``, ``atan2``, ...) and writes unsuffixed,
i.e. double, literals (``2.``, ``1.0000000000000001e-01``): on a Cortex-M4F each
such call or literal widens to double and runs in software.  No CasADi option
changes that (it has ``casadi_real``, ``infinity`` and ``nan`` only).
:func:`float_source` therefore rewrites the generated text: every floating
literal outside comments and strings gets the ``f`` suffix and every call of a
``<math.h>`` double function becomes its ``f`` twin (``sinf``, ``sqrtf``, ...).
This is done on the text rather than with the firmware harness's force-included
``prelude.h`` (macros over the standard names plus GCC's
``-fsingle-precision-constant``) because the package must compile as it is,
with any C99 compiler and any flags: redefining standard function names as
macros is undefined behaviour in C99 (7.1.3), and clang has no
``-fsingle-precision-constant``.  A literal ``0.1`` becomes ``0.1f``, the float
nearest to 0.1 (a single rounding from the decimal, not double then float).
The float package compiles with ``-Wdouble-promotion`` (GCC and clang) and
``-Wfloat-conversion`` (GCC), and its Cortex-M4F objects call no ``__aeabi_d*``
routine and no double libm function (checked by the tests).

``infinity`` and ``nan`` are generated as ``((casadi_real)INFINITY)`` and
``((casadi_real)NAN)``: ``INFINITY`` is a float constant, and clang warns about
its implicit promotion in the double package.  CasADi's functions keep the
``(iw, w, mem)`` arguments whether they use them or not: the generated files
silence ``-Wunused-parameter`` for themselves with a GCC/clang pragma.
"""

import importlib.resources
import os
import pathlib
import re

import casadi as ca
import numpy as np

from vrpguide import kinematics, status, vehicles
from vrpguide.guidance import mission, path, vrp
from vrpguide.loop import autopilot, settings
from vrpguide.native import c_source

PRECISIONS = ("double", "float")
PREFIX = "VRPGUIDE"
STEM = "vrpguide_autopilot"
FUNCTION_NAMES = ("vrpguide_autopilot", "vrpguide_start", "vrpguide_check")
DEFAULT_ACCEPTANCE_RADIUS = 5.0  # m, the default of vrpguide_parameters_default (MSS SIMremus100's R_switch)
# The flags every file of the package compiles with on GCC and clang (the float package adds nothing).
STRICT_FLAGS = ("-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-Wdouble-promotion")
PACKAGE_TEMPLATES = "firmware/package"
HAND_WRITTEN = ("vrpguide_controller.c", "vrpguide_controller.h")
LIBRARY_SOURCES = ("vrpguide_autopilot.c", "vrpguide_controller.c", "vrpguide_mission.c", "vrpguide_parameters.c")
# The <math.h> double functions whose calls the float rewrite turns into their float twins.
MATH_FUNCTIONS = (
    "acos acosh asin asinh atan atan2 atanh cbrt ceil copysign cos cosh erf erfc exp exp2 expm1 fabs fdim floor "
    "fma fmax fmin fmod hypot ldexp log log10 log1p log2 nearbyint pow remainder rint round sin sinh sqrt tan "
    "tanh trunc"
).split()
_C_TOKEN = re.compile(
    r"""
    (?P<comment>/\*.*?\*/|//[^\n]*)
    |(?P<string>"(?:\\.|[^"\\\n])*"|'(?:\\.|[^'\\\n])*')
    |(?P<number>(?<![\w.])(?:(?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+)(?P<suffix>[fFlL]?)(?![\w.]))
    |(?P<call>\b(?:"""
    + "|".join(MATH_FUNCTIONS)
    + r""")(?=\s*\())
    """,
    re.S | re.X,
)


def float_source(text: str) -> str:
    """C ``text`` with float literals (suffix ``f``) and float ``<math.h>`` calls (``sinf`` for ``sin``).

    Comments, string and character literals are left alone; integer literals
    stay integers; a ``long double`` suffix ``L`` becomes ``f``.
    """

    def rewrite(match):
        if match["number"]:
            return match["number"][: len(match["number"]) - len(match["suffix"])] + "f"
        if match["call"]:
            return match["call"] + "f"
        return match[0]

    return _C_TOKEN.sub(rewrite, text)


def double_tokens(text: str) -> list[str]:
    """The double literals and double ``<math.h>`` calls of C ``text`` (outside comments and strings)."""
    found = []
    for match in _C_TOKEN.finditer(text):
        if match["number"] and match["suffix"] not in ("f", "F"):
            found.append(match["number"])
        elif match["call"]:
            found.append(match["call"] + "(")
    return found


def _check_precision(precision):
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {', '.join(PRECISIONS)}, got {precision!r}")


def start_function(vehicle, parameters, name="vrpguide_start"):
    """``name(y, p, leg) -> x``: the controller state with the particle abreast of the measured VRP, ``z_int = 0``.

    ``varpi = t . (p_vrp - w_start)`` with the leg's unit tangent ``t`` and the VRP
    ``p_vrp = p + R(Theta) E`` (NED; eqs. 2a, 4): the projection of the VRP on the
    leg's line, as the simulator starts a run.
    """
    y = vehicle.state_layout.symbol("y")
    p = parameters.symbol("p")
    leg_vector = path.LEG_LAYOUT.symbol("leg")
    eta = vehicle.state_layout.split(y)["eta"]
    rotation = kinematics.euler_rotation(eta[3], eta[4], eta[5])
    vrp_position = eta[0:3] + rotation @ parameters.split(p)["vrp"]
    leg = path.leg_of(leg_vector)
    varpi = ca.dot(leg.frame.tangent, vrp_position - leg.start)
    layout = vrp.controller_layout()
    state = ca.vertcat(*[varpi if f.name == "varpi" else ca.SX.zeros(f.size) for f in layout.fields])
    return ca.Function(name, [y, p, leg_vector], [state], ["y", "p", "leg"], ["x"], {"cse": True})


def check_function(parameters, name="vrpguide_check"):
    """``name(p, leg) -> (parameters_valid, leg_valid)``: 1.0 or 0.0 each.

    ``parameters_valid`` is the autopilot's own test of ``p``; ``leg_valid``
    that of a mission's legs (:class:`~vrpguide.guidance.mission.WaypointPath`):
    finite, ``last`` 0 or 1, longer than ``COINCIDENT_TOLERANCE`` and than twice
    the acceptance radius (the spheres of its ends do not overlap), and with a
    horizontal extent above ``VERTICAL_TOLERANCE`` times its length.
    """
    p = parameters.symbol("p")
    leg_vector = path.LEG_LAYOUT.symbol("leg")
    leg = path.leg_of(leg_vector)
    frame = leg.frame
    radius = parameters.split(p)["acceptance_radius"]
    conditions = [ca.fabs(v) < ca.inf for v in ca.vertsplit(leg_vector)]
    conditions += [
        (leg.last == 0) + (leg.last == 1) > 0,
        frame.length > mission.COINCIDENT_TOLERANCE,
        frame.horizontal > mission.VERTICAL_TOLERANCE * frame.length,
        2 * radius < frame.length,
    ]
    return ca.Function(
        name,
        [p, leg_vector],
        [autopilot.parameters_valid(parameters, p), autopilot.all_of(conditions)],
        ["p", "leg"],
        ["parameters_valid", "leg_valid"],
        {"cse": True},
    )


def controller_functions(vehicle: vehicles.Vehicle) -> tuple[ca.Function, ca.Function, ca.Function]:
    """The three generated functions of the package: ``(autopilot, start, check)`` (see the module docstring)."""
    parameters = settings.parameter_layout(vehicle)
    return (
        autopilot.autopilot_function(vehicle, parameters, name=FUNCTION_NAMES[0]),
        start_function(vehicle, parameters, FUNCTION_NAMES[1]),
        check_function(parameters, FUNCTION_NAMES[2]),
    )


def _preamble(vehicle, precision, source, summary):
    lines = [
        "/* vrpguide generated code: do not edit.",
        f" * Source: {source}",
        f" * Regenerate: vrpguide export-c DIR --vehicle {vehicle.name} --precision {precision}",
        f" * vrpguide {c_source._version()}, CasADi {ca.__version__}; "
        f"vehicle {vehicle.name} ({vehicle.title}), {precision}",
        " *",
    ]
    lines += [f" * {line}".rstrip() for line in summary.replace("*/", "* /").splitlines()]
    return "\n".join(lines + [" */", ""])


def _replace_once(text, old, new, where):
    if text.count(old) != 1:
        raise RuntimeError(f"{where}: expected exactly one {old!r} to replace; the generated code has changed")
    return text.replace(old, new)


UNUSED_PARAMETERS_PRAGMA = (
    "/* CasADi's functions take (iw, w, mem) whether they use them or not. */\n"
    "#if defined(__GNUC__)\n"
    '#pragma GCC diagnostic ignored "-Wunused-parameter"\n'
    "#endif\n"
)


def _casadi_text(functions, precision):
    options = {
        "casadi_real": precision,
        "casadi_int": "int32_t",
        "infinity": "((casadi_real)INFINITY)",
        "nan": "((casadi_real)NAN)",
    }
    text = c_source.casadi_source(functions, STEM, options)
    return [text[f"{STEM}.c"], text[f"{STEM}.h"]]


def work_sizes(header_text):
    """``{function: {"ARG": n, "RES": n, "IW": n, "W": n}}`` from the ``_SZ_`` macros of a CasADi header."""
    sizes = {}
    for name, kind, value in re.findall(r"#define (\w+)_SZ_(ARG|RES|IW|W) (\d+)", header_text):
        sizes.setdefault(name, {})[kind] = int(value)
    return sizes


def autopilot_source(vehicle, precision):
    """``{vrpguide_autopilot.c: text, vrpguide_autopilot.h: text}`` of the three generated functions."""
    _check_precision(precision)
    functions = controller_functions(vehicle)
    c_text, h_text = _casadi_text(functions, precision)
    types = (
        f"#ifndef casadi_real\n#define casadi_real {precision}\n#endif\n\n"
        "#ifndef casadi_int\n#define casadi_int int32_t\n#endif\n"
    )
    c_text = _replace_once(c_text, types, '#include "vrpguide_layout.h"\n\n' + UNUSED_PARAMETERS_PRAGMA, STEM + ".c")
    h_text = '#include "vrpguide_layout.h"\n\n' + _replace_once(h_text, types, "", STEM + ".h")
    if precision == "float":
        c_text, h_text = float_source(c_text), float_source(h_text)
    summary = "\n".join(f"{f.name()}: {_signature(f)}" for f in functions)
    summary += "\nOne sampling period of the autopilot, the start of a mission, the checks of p and of a leg."
    head = _preamble(vehicle, precision, "vrpguide/loop/autopilot.py, vrpguide/native/firmware.py", summary)
    return {f"{STEM}.c": head + c_text, f"{STEM}.h": head + c_source.guarded(f"{STEM}.h", h_text)}


def _signature(function):
    inputs = ", ".join(f"{function.name_in(k)}[{function.nnz_in(k)}]" for k in range(function.n_in()))
    outputs = ", ".join(f"{function.name_out(k)}[{function.nnz_out(k)}]" for k in range(function.n_out()))
    return f"({inputs}) -> ({outputs})"


def literal(value: float, precision: str) -> str:
    """A C literal of ``casadi_real`` ``value`` that reads back exactly (shortest round trip)."""
    value = float(value)
    if np.isinf(value):
        return f"({'-' if value < 0 else ''}(vrpguide_real)INFINITY)"
    if np.isnan(value):
        raise ValueError("a literal must not be NaN")
    if precision == "float":
        single = np.float32(value)
        if value == 0 or 1e-4 <= abs(value) < 1e7:
            return np.format_float_positional(single, unique=True, trim="0") + "f"
        return np.format_float_scientific(single, unique=True, trim="0") + "f"
    return repr(value)


def _identifier(text):
    return re.sub(r"\W+", "_", text).strip("_").upper()


def layouts(vehicle):
    """``((macro prefix, title, layout, per-entry macros), ...)`` of the vectors the package exchanges."""
    return (
        ("STATE", "controller state x (vrpguide_controller.state)", vrp.controller_layout(), True),
        ("MEASUREMENT", "measurement y: the measured vehicle state", vehicle.state_layout, True),
        ("COMMANDS", "commands ui: the actuator commands, within the limits", vehicle.input_layout, True),
        (
            "PARAMETERS",
            "parameter vector p (set it by name: vrpguide_parameters)",
            settings.parameter_layout(vehicle),
            False,
        ),
        ("LEG", "the active leg, built by the mission manager", path.LEG_LAYOUT, True),
        ("LOG", "log row (vrpguide_controller.log)", autopilot.log_layout(vehicle), False),
    )


def _layout_lines(prefix, title, layout, entries):
    lines = [f"/* ---- {title} ---- */"]
    lines += layout.c_definitions(f"{PREFIX}_{prefix}")
    for field in layout.fields:
        for bound, name in ((field.low, "MIN"), (field.high, "MAX")):
            if bound is not None and field.size == 1:
                macro = f"{PREFIX}_{prefix}_{_identifier(field.name)}_{name}"
                lines.append(f"#define {macro} ({bound[0]!r}) /* {field.unit} */")
    if entries:
        names = [_identifier(label) for label in layout.labels]
        if len(set(names)) != len(names):
            raise ValueError(f"layout {layout.name!r}: entry labels are not unique as C names")
        lines.append(f"/* Index of each entry of the {layout.name}. */")
        for index, (name, label, unit) in enumerate(zip(names, layout.labels, layout.units)):
            lines.append(f"#define {PREFIX}_{prefix}_{name} {index} /* {label} ({unit}) */")
    return lines + [""]


def _parameter_members(vehicle):
    layout = settings.parameter_layout(vehicle)
    lines = []
    for field in layout.fields:
        units = field.unit if isinstance(field.unit, str) else ", ".join(field.unit)
        listed = ", ".join(field.entry_labels)
        labels = f" [{listed}]" if field.size > 1 and listed not in field.description else ""
        declaration = f"vrpguide_real {field.name}" + (f"[{field.size}]" if field.size > 1 else "") + ";"
        lines.append(f"    {declaration:34s} /* {units}: {field.description}{labels} */")
    return lines


def layout_header(vehicle, precision, sizes):
    """``vrpguide_layout.h``: types, layouts with units, status and event codes, the parameter struct, work sizes."""
    _check_precision(precision)
    lines = [
        f'#define {PREFIX}_VEHICLE "{vehicle.name}" /* {vehicle.title} */',
        f"#define {PREFIX}_PRECISION_{precision.upper()} 1",
        "",
        "#include <stdint.h>",
        "",
        "/* The real type of every vector (CasADi's casadi_real) and CasADi's integer type. */",
        f"#define casadi_real {precision}",
        "#define casadi_int int32_t",
        "typedef casadi_real vrpguide_real;",
        "",
        "/* Offsets are 0-based; units SI and radians (rpm for propellers); frames as vrpguide's: NED",
        " * positions, BODY velocities, ZYX Euler angles, track errors in the path frame. */",
        "",
    ]
    for prefix, title, layout, entries in layouts(vehicle):
        lines += _layout_lines(prefix, title, layout, entries)
    lines += status.c_definitions(PREFIX)
    lines.append("/* The controller's step returns running, complete, invalid_input or non_finite. */")
    lines += [
        "",
        "/* The active leg's end reached in a period (vrpguide_controller.reached). */",
        f"#define {PREFIX}_REACHED_NO {mission.NO_SWITCH}",
        f"#define {PREFIX}_REACHED_SPHERE {mission.SPHERE_SWITCH} /* the VRP entered the sphere of acceptance */",
        f"#define {PREFIX}_REACHED_PLANE {mission.PLANE_SWITCH} /* it passed the plane through the leg's end */",
        "",
        "/* Work sizes of the generated functions (vrpguide_autopilot.h), and the largest (at least 1: C has",
        " * no empty arrays), the sizes of vrpguide_controller's work arrays. */",
    ]
    for function, values in sizes.items():
        for kind in ("ARG", "RES", "IW", "W"):
            lines.append(f"#define {_identifier(function)}_SZ_{kind} {values[kind]}")
    for kind in ("ARG", "RES", "IW", "W"):
        largest = max(1, *(values[kind] for values in sizes.values()))
        lines.append(f"#define {PREFIX}_WORK_SZ_{kind} {largest}")
    lines += [
        "",
        "/* The tunables of the autopilot, by name (units and meaning as the VRPGUIDE_PARAMETERS_* layout).",
        " * Fill with vrpguide_parameters_default() and change what you need. rate_limits and",
        " * divergence_limit are checked but not applied by the autopilot: they belong to the simulator's",
        " * actuator model and divergence test. */",
        "typedef struct vrpguide_parameters {",
        *_parameter_members(vehicle),
        "} vrpguide_parameters;",
        "",
        "/* The package's defaults: vrpguide.GuidanceSettings() and an acceptance radius of "
        f"{DEFAULT_ACCEPTANCE_RADIUS} m. */",
        "void vrpguide_parameters_default(vrpguide_parameters* parameters);",
        "/* The parameter vector p of the generated functions. */",
        "void vrpguide_parameters_pack(const vrpguide_parameters* parameters, "
        f"vrpguide_real p[{PREFIX}_PARAMETERS_SIZE]);",
    ]
    summary = (
        "The layouts of the vectors the controller exchanges, with units and meaning, the status and\n"
        "event codes, the parameter struct and the work sizes."
    )
    text = "\n".join(lines)
    if precision == "float":
        text = float_source(text)
    head = _preamble(vehicle, precision, "vrpguide/layouts.py, vrpguide/native/firmware.py", summary)
    return {"vrpguide_layout.h": head + c_source.guarded("vrpguide_layout.h", text)}


def default_parameters(vehicle):
    """The parameter vector of :func:`vrpguide_parameters_default` (float64)."""
    return settings.GuidanceSettings().pack(vehicle, DEFAULT_ACCEPTANCE_RADIUS)


def parameters_initializer(vehicle, p, precision, indent="    "):
    """C designated initializers (``.k_p = {...},``) of ``vrpguide_parameters`` from a parameter vector ``p``."""
    layout = settings.parameter_layout(vehicle)
    values = layout.split(np.asarray(p, dtype=float))
    lines = []
    for field in layout.fields:
        literals = [literal(v, precision) for v in np.atleast_1d(values[field.name])]
        value = literals[0] if field.size == 1 else "{" + ", ".join(literals) + "}"
        lines.append(f"{indent}.{field.name} = {value},")
    return lines


def parameters_source(vehicle, precision):
    """``vrpguide_parameters.c``: :func:`vrpguide_parameters_default` and the packing into ``p``."""
    _check_precision(precision)
    layout = settings.parameter_layout(vehicle)
    defaults = layout.split(default_parameters(vehicle))
    lines = [
        "#include <math.h>",
        "",
        '#include "vrpguide_layout.h"',
        "",
        "void vrpguide_parameters_default(vrpguide_parameters* parameters)",
        "{",
    ]
    for field in layout.fields:
        for k, value in enumerate(np.atleast_1d(defaults[field.name])):
            member = f"parameters->{field.name}" + (f"[{k}]" if field.size > 1 else "")
            lines.append(f"    {member} = {literal(value, precision)};")
    lines += [
        "}",
        "",
        "void vrpguide_parameters_pack(const vrpguide_parameters* parameters, "
        f"vrpguide_real p[{PREFIX}_PARAMETERS_SIZE])",
        "{",
    ]
    for field in layout.fields:
        offset = f"{PREFIX}_PARAMETERS_{_identifier(field.name)}_OFFSET"
        if field.size == 1:
            lines.append(f"    p[{offset}] = parameters->{field.name};")
        else:
            for k in range(field.size):
                lines.append(f"    p[{offset} + {k}] = parameters->{field.name}[{k}];")
    lines.append("}")
    summary = "vrpguide_parameters_default and vrpguide_parameters_pack: the parameter struct and the vector p."
    head = _preamble(vehicle, precision, "vrpguide/loop/settings.py, vrpguide/native/firmware.py", summary)
    return {"vrpguide_parameters.c": head + "\n".join(lines) + "\n"}


def _template(name):
    return (importlib.resources.files("vrpguide.native") / name).read_text(encoding="utf-8")


def mission_source(vehicle, precision):
    """``vrpguide_mission.c/.h``: the mission manager of ``native/templates``, on ``vrpguide_real``."""
    _check_precision(precision)
    header = _replace_once(
        _template("templates/mission.h"),
        "#ifndef casadi_real\n#define casadi_real double\n#endif\n",
        '#include "vrpguide_layout.h"\n',
        "templates/mission.h",
    )
    source = _template("templates/mission.c")
    summary = "vrpguide_mission_leg: the active leg of a mission of any length (vrpguide.guidance.mission)."
    head = _preamble(vehicle, precision, "vrpguide/native/templates/mission.c", summary)
    files = {"vrpguide_mission.c": source, "vrpguide_mission.h": header}
    if precision == "float":
        files = {name: float_source(text) for name, text in files.items()}
    return {name: head + text for name, text in files.items()}


def _substitute(text, values):
    for key, value in values.items():
        text = text.replace(f"@{key}@", value)
    leftover = re.findall(r"@[A-Z_]+@", text)
    if leftover:
        raise RuntimeError(f"template placeholders left: {sorted(set(leftover))}")
    return text


def _markdown_table(layout, members=False):
    """A Markdown table of ``layout``'s entries; ``members``: name them as members of the C struct (``k_p[0]``)."""
    rows = ["| index | entry | unit | field: meaning |", "| ---: | --- | --- | --- |"]
    index = 0
    for field in layout.fields:
        for k, (label, unit) in enumerate(zip(field.entry_labels, field.entry_units)):
            entry = f"`{label}`"
            if members:
                member = f"{field.name}[{k}]" if field.size > 1 else field.name
                entry = f"`{member}`" + (f" ({label})" if label != member else "")
            meaning = field.description.replace("|", "\\|")
            rows.append(f"| {index} | {entry} | {unit} | `{field.name}`: {meaning} |")
            index += 1
    return "\n".join(rows)


def example_source(vehicle, precision):
    """``example/main.c``, a complete example (float literals in the float package)."""
    text = _substitute(
        _template(f"{PACKAGE_TEMPLATES}/example_main.c"), {"VEHICLE": vehicle.name, "PRECISION": precision}
    )
    return float_source(text) if precision == "float" else text


def readme(vehicle, precision):
    """The package's README.md for firmware engineers (with the example)."""
    tables = {
        f"TABLE_{prefix}": _markdown_table(layout, members=prefix == "PARAMETERS")
        for prefix, _, layout, _ in layouts(vehicle)
    }
    return _substitute(
        _template(f"{PACKAGE_TEMPLATES}/README.md"),
        {
            "VEHICLE": vehicle.name,
            "TITLE": vehicle.title,
            "PRECISION": precision,
            "VERSION": c_source._version(),
            "CASADI": ca.__version__,
            "RADIUS": repr(DEFAULT_ACCEPTANCE_RADIUS),
            "EXAMPLE": example_source(vehicle, precision).rstrip(),
            **tables,
        },
    )


def package_files(vehicle: vehicles.Vehicle | str, precision: str) -> dict[str, str]:
    """``{relative path: text}`` of the whole package for ``vehicle`` and ``precision``: deterministic text.

    Parameters
    ----------
    vehicle : :class:`~vrpguide.vehicles.Vehicle` or its name.
    precision : ``"double"`` or ``"float"``, the ``casadi_real`` of every vector.
    """
    _check_precision(precision)
    if isinstance(vehicle, str):
        vehicle = vehicles.get(vehicle)
    files = autopilot_source(vehicle, precision)
    files.update(layout_header(vehicle, precision, work_sizes(files[f"{STEM}.h"])))
    files.update(parameters_source(vehicle, precision))
    files.update(mission_source(vehicle, precision))
    for name in HAND_WRITTEN:
        files[name] = _template(f"{PACKAGE_TEMPLATES}/{name}")
    values = {"VEHICLE": vehicle.name, "PRECISION": precision}
    files["example/main.c"] = example_source(vehicle, precision)
    files["CMakeLists.txt"] = _substitute(_template(f"{PACKAGE_TEMPLATES}/CMakeLists.txt"), values)
    files["Makefile"] = _substitute(_template(f"{PACKAGE_TEMPLATES}/Makefile"), values)
    files["cmake/cortex-m4f.cmake"] = _template(f"{PACKAGE_TEMPLATES}/cortex-m4f.cmake")
    files["README.md"] = readme(vehicle, precision)
    return dict(sorted(files.items()))


def export(directory: str | os.PathLike, vehicle: vehicles.Vehicle | str, precision: str) -> list[pathlib.Path]:
    """Write the package of :func:`package_files` into ``directory`` (created); returns the paths written.

    Files of an earlier export are overwritten; other files are left alone.
    """
    directory = pathlib.Path(directory)
    written = []
    for name, text in package_files(vehicle, precision).items():
        target = directory / name
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(text, encoding="utf-8", newline="\n")
        written.append(target)
    return written
