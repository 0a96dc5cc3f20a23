"""C source of the registry's Functions and of the time-loop driver: deterministic text.

Each generated file opens with a fixed preamble (no timestamp, no path) naming
the symbolic module it comes from, the regeneration command and the versions,
followed by the summaries of the functions it holds; then CasADi's own code.
The same text on every machine and every rerun: CasADi is pinned exactly and
every constant is computed on Python floats.
"""

import importlib.resources
import pathlib
import tempfile

import casadi as ca

from vrpguide import registry

REGENERATE = "python -m codegen"
DRIVER_STEM = "vrpguide_driver"


def _version():
    from vrpguide import __version__

    return __version__


def _preamble(source, summaries):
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


def casadi_source(functions, stem):
    """``{stem.c: text, stem.h: text}`` of CasADi's code generator for ``functions`` (no preamble)."""
    generator = ca.CodeGenerator(stem, {"with_header": True})
    for function in functions:
        generator.add(function)
    with tempfile.TemporaryDirectory() as directory:
        generator.generate(directory + "/")
        return {
            name: (pathlib.Path(directory) / name).read_text(encoding="utf-8") for name in (f"{stem}.c", f"{stem}.h")
        }


def module_source(module, functions, summaries):
    """The generated files of the symbolic module ``module`` (``generated/vrpguide_<module>.c/.h``)."""
    stem = f"vrpguide_{module}"
    preamble = _preamble(f"vrpguide/{module}.py", summaries)
    return {name: preamble + text for name, text in casadi_source(functions, stem).items()}


def driver_source(step):
    """``vrpguide_driver.c/.h``: the time loop around the closed-loop step ``step`` (a casadi.Function)."""
    templates = importlib.resources.files("vrpguide") / "templates"
    replacements = {
        "@STEP@": step.name(),
        "@STEP_HEADER@": "vrpguide_closed_loop.h",
        "@NX@": str(step.nnz_in(0)),
        "@NU@": str(step.nnz_in(1)),
        "@NLOG@": str(step.nnz_out(1)),
        "@NP@": str(step.nnz_in(2)),
    }
    # The driver copies x_next into x and reads the status from the first log entry.
    from vrpguide import closed_loop

    if step.nnz_out(0) != step.nnz_in(0) or closed_loop.LOG[0][0] != "status":
        raise ValueError(f"{step.name()} does not have the shape the driver needs (x_next like x, status first)")
    summary = (
        "vrpguide_simulate:",
        "  runs periods of vrpguide_closed_loop_step in a loop, logging each one, and stops",
        "  at the end of the path, on divergence or at the first non-finite value.",
    )
    preamble = _preamble("vrpguide/templates/driver.c", [])
    preamble = preamble.replace(" */\n", "".join(f" * {line}\n" for line in summary) + " */\n")
    files = {}
    for suffix in ("c", "h"):
        text = (templates / f"driver.{suffix}").read_text(encoding="utf-8")
        for key, value in replacements.items():
            text = text.replace(key, value)
        files[f"{DRIVER_STEM}.{suffix}"] = preamble + text
    return files


def library_source(layout=None):
    """Every generated file of the registry, ``{file name: text}``, in a fixed order."""
    from vrpguide import parameters

    layout = layout or parameters.ParameterLayout()
    built = registry.functions(layout)
    modules = {}
    for entry in registry.entries():
        modules.setdefault(entry.module, []).append(entry)
    files = {}
    for module, members in modules.items():
        functions = [built[entry.name] for entry in members]
        files.update(module_source(module, functions, [(entry.name, entry.summary) for entry in members]))
    files.update(driver_source(built[registry.STEP]))
    return dict(sorted(files.items()))
