"""C source of the registry's Functions, the layout header and the time-loop driver: deterministic text.

Each generated file opens with a fixed preamble (no timestamp, no path) naming
the symbolic module it comes from, the regeneration command and the versions,
followed by the summaries of the functions it holds; then CasADi's own code
(in ``.c`` files with the exact rewrites of :mod:`vrpguide.native.fast_paths`),
inside an include guard for headers.  The same text on every machine and every
rerun: CasADi is pinned exactly and every constant is computed on Python
floats.  A vehicle's files live in ``generated/<vehicle>/``.
"""

import importlib.resources
import pathlib
import tempfile

import casadi as ca

from vrpguide import status, vehicles
from vrpguide.guidance import path, vrp
from vrpguide.loop import autopilot, closed_loop, settings
from vrpguide.native import fast_paths, registry
from vrpguide.vehicles import CURRENT_LAYOUT

REGENERATE = "python -m codegen"


def _version():
    from vrpguide import __version__

    return __version__


def preamble(source, summaries):
    """The fixed comment block that opens every generated file."""
    lines = [
        "/* vrpguide generated code: do not edit.",
        f" * Source: {source}",
        f" * Regenerate: {REGENERATE}",
        f" * vrpguide {_version()}, CasADi {ca.__version__}",
        " *",
    ]
    for name, summary in summaries:
        lines.append(f" * {name}:")
        lines.extend(f" *   {line}".rstrip() for line in summary.replace("*/", "* /").splitlines())
    lines.append(" */")
    return "\n".join(lines) + "\n"


def guarded(name, text):
    """``text`` of the header file ``name`` inside an include guard."""
    guard = name.upper().replace(".", "_").replace("-", "_")
    return f"#ifndef {guard}\n#define {guard}\n\n{text.rstrip()}\n\n#endif /* {guard} */\n"


def casadi_source(functions, stem, options=None):
    """``{stem.c: text, stem.h: text}`` of CasADi's code generator for ``functions`` (no preamble); ``options``:
    more of the generator's options (e.g. ``casadi_real``)."""
    generator = ca.CodeGenerator(stem, {"with_header": True, **(options or {})})
    for function in functions:
        generator.add(function)
    with tempfile.TemporaryDirectory() as directory:
        generator.generate(directory + "/")
        return {
            name: (pathlib.Path(directory) / name).read_text(encoding="utf-8") for name in (f"{stem}.c", f"{stem}.h")
        }


def part_source(stem, source, functions, summaries):
    """The generated ``stem.c`` and ``stem.h`` of a group of Functions from the module ``source``."""
    text = casadi_source(functions, stem)
    head = preamble(source, summaries)
    return {
        f"{stem}.c": head + fast_paths.rewrite(text[f"{stem}.c"]),
        f"{stem}.h": head + guarded(f"{stem}.h", text[f"{stem}.h"]),
    }


def layout_header(vehicle):
    """``vrpguide_<vehicle>_layout.h``: offsets, sizes, units and meaning of every vector, and the status codes."""
    base = registry.prefix(vehicle)
    lines = []
    sections = [
        ("STATE", vehicle.state_layout),
        ("INPUT", vehicle.input_layout),
        ("CURRENT", CURRENT_LAYOUT),
        ("CONTROLLER", vrp.controller_layout()),
        ("LEG", path.LEG_LAYOUT),
        ("PLANT", vehicle.plant_layout),
        ("PARAMETERS", settings.parameter_layout(vehicle)),
        ("AUTOPILOT_LOG", autopilot.log_layout(vehicle)),
        ("CLOSED_LOOP_STATE", closed_loop.state_layout(vehicle)),
        ("STEP_INPUT", closed_loop.INPUT_LAYOUT),
        ("CLOSED_LOOP_LOG", closed_loop.log_layout(vehicle)),
    ]
    if vehicle.quaternion_state_layout is not None:
        sections.insert(1, ("STATE_QUATERNION", vehicle.quaternion_state_layout))
    for name, layout in sections:
        lines += layout.c_definitions(f"{base}_{name}") + [""]
    lines.append('#include "vrpguide_status.h" /* the status codes of the autopilot and the closed-loop step */')
    stem = f"{base}_layout"
    summary = [(stem, f"The layouts of the vectors of the {vehicle.title} library, with units (0-based offsets).")]
    return {f"{stem}.h": preamble("vrpguide/layouts.py", summary) + guarded(f"{stem}.h", "\n".join(lines))}


def law_layout_header(vehicle, law):
    """``vrpguide_<vehicle>_<law>_layout.h``: the layouts of a law's autopilot and closed loop (not the VRP law's,
    which are in the vehicle's layout header)."""
    base = registry.driver_prefix(vehicle, law)
    sections = [
        ("CONTROLLER", closed_loop.controller_layout(vehicle, law)),
        ("PARAMETERS", registry.parameter_layout(vehicle, law)),
        ("AUTOPILOT_LOG", closed_loop.autopilot_log_layout(vehicle, law)),
        ("CLOSED_LOOP_STATE", closed_loop.state_layout(vehicle, law)),
        ("CLOSED_LOOP_LOG", closed_loop.log_layout(vehicle, law)),
    ]
    lines = [f'#include "{registry.prefix(vehicle)}_layout.h" /* the vehicle, the leg, the step input */', ""]
    for name, layout in sections:
        lines += layout.c_definitions(f"{base}_{name}") + [""]
    stem = f"{base}_layout"
    summary = [
        (stem, f"The layouts of the {law} vectors of the {vehicle.title} library, with units (0-based offsets).")
    ]
    return {f"{stem}.h": preamble("vrpguide/layouts.py", summary) + guarded(f"{stem}.h", "\n".join(lines))}


def mission_source():
    """``vrpguide_mission.c/.h``: the mission manager (:mod:`vrpguide.guidance.mission`'s twin in C)."""
    templates = importlib.resources.files("vrpguide.native") / "templates"
    summary = [
        ("vrpguide_mission_leg", "builds the active leg of a mission of any length (vrpguide.guidance.mission).")
    ]
    head = preamble("vrpguide/native/templates/mission.c", summary)
    return {
        f"vrpguide_mission.{suffix}": head + (templates / f"mission.{suffix}").read_text(encoding="utf-8")
        for suffix in ("c", "h")
    }


def status_header():
    """``vrpguide_status.h``: the status codes shared by every function (:mod:`vrpguide.status`)."""
    summary = [("vrpguide_status.h", "The status codes of every generated function, with their precedence.")]
    text = "\n".join(status.c_definitions("VRPGUIDE"))
    return {"vrpguide_status.h": preamble("vrpguide/status.py", summary) + guarded("vrpguide_status.h", text)}


def driver_source(vehicle, step, law="vrp", prefix=None):
    """``<prefix>_driver.c/.h``: the time loop around the closed-loop step ``step`` (a casadi.Function) of ``law``.

    ``prefix`` (default :func:`vrpguide.native.registry.driver_prefix`) names the driver's symbols and files,
    and the step's header ``<prefix>_closed_loop.h``.
    """
    base = registry.driver_prefix(vehicle, law) if prefix is None else prefix
    summary = (
        f"{base}_simulate",
        f"runs periods of {step.name()} in a loop along a mission of any length, feeding\n"
        "its legs, logging each period, and stops at the end of the mission, on divergence,\n"
        "on invalid input, outside the model's domain or at the first non-finite value.",
    )
    return driver_files(step, closed_loop.log_layout(vehicle, law), base, "driver", path.LEG_LAYOUT.size, summary)


def driver_files(step, log, base, template, leg_size, summary):
    """``{<base>_driver.c, .h}``: the template ``templates/<template>.c/.h`` around the closed-loop step ``step``.

    ``log``: the step's log layout; ``leg_size``: the size of the leg input the template feeds;
    ``summary``: ``(symbol, text)`` of the preamble.
    """
    if step.nnz_out(0) != step.nnz_in(0) or step.nnz_out(1) != log.size or step.nnz_in(3) != leg_size:
        raise ValueError(f"{step.name()} does not have the shape the driver needs (x_next like x, the log layout)")
    replacements = {
        "@PREFIX_UPPER@": base.upper(),
        "@PREFIX@": base,
        "@GUARD@": f"{base.upper()}_DRIVER_H",
        "@STEP@": step.name(),
        "@STEP_HEADER@": f"{base}_closed_loop.h",
        "@NX@": str(step.nnz_in(0)),
        "@NU@": str(step.nnz_in(1)),
        "@NLOG@": str(step.nnz_out(1)),
        "@NP@": str(step.nnz_in(2)),
        "@NLEG@": str(step.nnz_in(3)),
        "@NPLANT@": str(step.nnz_in(4)),
        "@STATUS@": str(log.offset("status")),
        "@REACHED@": str(log.offset("reached")),
    }
    templates = importlib.resources.files("vrpguide.native") / "templates"
    head = preamble(f"vrpguide/native/templates/{template}.c", [summary])
    files = {}
    for suffix in ("c", "h"):
        text = (templates / f"{template}.{suffix}").read_text(encoding="utf-8")
        for key, value in replacements.items():
            text = text.replace(key, value)
        files[f"{base}_driver.{suffix}"] = head + text
    return files


def library_source(vehicle):
    """Every generated file of ``vehicle``'s library, ``{file name: text}``, in a fixed order."""
    built = registry.functions(vehicle)
    parts = {}
    for entry in registry.entries(vehicle):
        parts.setdefault((entry.part, entry.source), []).append(entry)
    files = {}
    for (part, source), members in parts.items():
        stem = f"{registry.prefix(vehicle)}_{part}"
        functions = [built[entry.name] for entry in members]
        files.update(part_source(stem, source, functions, [(entry.name, entry.summary) for entry in members]))
    files.update(layout_header(vehicle))
    files.update(status_header())
    files.update(mission_source())
    files.update(driver_source(vehicle, built[registry.step_name(vehicle)]))
    for law in registry.OTHER_LAWS:
        files.update(law_layout_header(vehicle, law))
        files.update(driver_source(vehicle, built[registry.step_name(vehicle, law)], law))
    return dict(sorted(files.items()))


def generated_tree():
    """``{relative path: text}`` of the whole committed ``generated/`` folder (one sub-folder per vehicle)."""
    files = {}
    for name in registry.generated_vehicles():
        for file_name, text in library_source(vehicles.get(name)).items():
            files[f"{name}/{file_name}"] = text
    return dict(sorted(files.items()))
