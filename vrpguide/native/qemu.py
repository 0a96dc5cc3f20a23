"""Run C code bare-metal on an emulated Cortex-M4F (QEMU ``mps2-an386``) and measure it.

The firmware harness (``firmware/qemu/`` beside this module, described in its
README.md) wraps a function ``int harness_step(const void* input, void* output)``:
its ``main`` reads records from a file through Arm semihosting, calls the step on
each, writes the outputs and the instructions each call executed. These plain
functions drive it:

* :func:`find_tools` locates the Arm GNU toolchain, newlib and QEMU
  (:func:`missing_tools_reason` says what is missing and how to install it);
* :func:`build_firmware` compiles and links an image for a precision
  (``"float"`` or ``"double"``, the ``casadi_real`` of the generated code);
  :func:`build_host_program` builds the same sources for the host, to compare;
* :func:`write_input_file`, :func:`run_firmware` and :func:`run_host_program` run them;
* :func:`image_sizes` and :func:`stack_usage` report the flash, RAM and stack.

Instruction counts come from QEMU's ``-icount shift=7`` (the virtual clock
advances 2^7 ns per guest instruction) read through a 25 MHz CMSDK timer: exact,
checked on every run against a step of known length (see the README).
Only the standard library, numpy and the host compiler search of :mod:`vrpguide.native.compiled` are used.
"""

import os
import pathlib
import re
import shlex
import shutil
import subprocess
import tempfile
from collections.abc import Sequence

import numpy as np

from vrpguide.native import compiled

INSTALL_COMMAND = "sudo apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm"
HARNESS_DIRECTORY = pathlib.Path(__file__).resolve().parent / "firmware" / "qemu"
MACHINE = "mps2-an386"
# 2^7 ns of virtual time per instruction; the 25 MHz timer then ticks 3.2 times per
# instruction, so every count rounds to the exact integer (shifts >= 6 do).
ICOUNT_SHIFT = 7
HARNESS_MAGIC = 0x48505256
PRECISIONS = {"float": np.dtype("<f4"), "double": np.dtype("<f8")}

TARGET_FLAGS = ("-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16")
C_FLAGS = (
    "-O2",
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-Wpedantic",
    "-Werror",
    # CasADi's generated functions take (iw, w, mem) whether they use them or not.
    "-Wno-unused-parameter",
    # No fused multiply-add, so that target and host round every operation alike.
    "-ffp-contract=off",
)
# float: no double arithmetic may remain (see prelude.h): -Wdouble-promotion catches
# float operands widened to double, -Wfloat-conversion double results narrowed to float.
FLOAT_FLAGS = ("-DHARNESS_FLOAT", "-Wdouble-promotion", "-Wfloat-conversion", "-fsingle-precision-constant")
TARGET_ONLY_FLAGS = ("-ffunction-sections", "-fdata-sections", "-fstack-usage", "-fcallgraph-info=su")
LINK_FLAGS = ("-nostartfiles", "--specs=nano.specs", "-Wl,--gc-sections")
DEFAULT_STACK_SIZE = 64 * 1024
HARNESS_SOURCES = ("startup.c", "semihosting.c", "harness.c", "counting.S")
CALIBRATION_SOURCE = HARNESS_DIRECTORY / "calibration.S"

EXIT_CODES = {
    1: "QEMU stopped abnormally",
    2: "the harness could not open its input file",
    3: "the input file does not match harness_signature (sizes or element size)",
    4: "a semihosting read or write failed",
    5: "the instruction counting failed its self-check",
    6: "the processor faulted",
    7: "the stack reached its limit",
}
# The sections of each category of image_sizes; code is everything in code memory but .rodata and .data.
_SECTION_CATEGORIES = {
    "text": (".vectors", ".text", ".ARM.exidx", ".ARM.extab", ".init_array"),
    "rodata": (".rodata",),
    "data": (".data",),
    "bss": (".bss",),
    "stack": (".stack",),
}


class FirmwareError(RuntimeError):
    """A build or a run failed; the message holds the command and its output."""


def _dtype(precision):
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {sorted(PRECISIONS)}, got {precision!r}")
    return PRECISIONS[precision]


def _search_tools():
    """``(tools, reason)``: the tool paths found, and what is missing ('' when nothing)."""
    programs = {"gcc": "arm-none-eabi-gcc", "size": "arm-none-eabi-size", "qemu": "qemu-system-arm"}
    tools = {key: shutil.which(program) for key, program in programs.items()}
    missing = [programs[key] for key, tool in tools.items() if tool is None]
    if missing:
        return tools, f"{', '.join(missing)} not found on PATH; install with: {INSTALL_COMMAND}"
    library = subprocess.run(
        [tools["gcc"], *TARGET_FLAGS, "-print-file-name=libm.a"], capture_output=True, text=True, check=False
    ).stdout.strip()
    if not os.path.isabs(library):
        return tools, f"newlib for Cortex-M4F (libm.a) not found; install with: {INSTALL_COMMAND}"
    machines = subprocess.run([tools["qemu"], "-machine", "help"], capture_output=True, text=True, check=False).stdout
    if MACHINE not in machines.split():
        return tools, f"{tools['qemu']} has no machine {MACHINE} (QEMU 6.0 or newer has it): {INSTALL_COMMAND}"
    return tools, ""


def find_tools() -> dict[str, str] | None:
    """The paths of the Arm toolchain and QEMU, or None when any is missing.

    Returns
    -------
    dict or None
        ``{"gcc": arm-none-eabi-gcc, "size": arm-none-eabi-size, "qemu": qemu-system-arm}``
        when all are found, newlib's libm for the Cortex-M4F is installed and QEMU has
        the ``mps2-an386`` machine; else None, and :func:`missing_tools_reason` says why.
    """
    tools, reason = _search_tools()
    return None if reason else tools


def missing_tools_reason() -> str:
    """Why :func:`find_tools` returns None, with the install command; '' when nothing is missing."""
    return _search_tools()[1]


def _tools():
    tools, reason = _search_tools()
    if reason:
        raise FirmwareError(reason)
    return tools


def _run(command, **kwargs):
    result = subprocess.run([str(part) for part in command], capture_output=True, text=True, check=False, **kwargs)
    if result.returncode != 0:
        raise FirmwareError(f"{' '.join(map(str, command))}\n{result.stdout}{result.stderr}")
    return result


def _object_names(sources):
    """Object file stems, one per source; two sources with one stem would overwrite each other's .o/.su."""
    stems = [pathlib.Path(source).stem for source in sources]
    duplicates = sorted({stem for stem in stems if stems.count(stem) > 1})
    if duplicates:
        raise ValueError(f"sources must have distinct file stems, these repeat: {duplicates}")
    return stems


def _c_flags(precision, include_dirs, prelude=True):
    """The C flags of a build; ``prelude=False`` for code that is float-clean by itself (no prelude.h, no
    -fsingle-precision-constant: a double literal or call left in float code fails the build)."""
    flags = list(C_FLAGS)
    if _dtype(precision) == PRECISIONS["float"]:
        flags += [flag for flag in FLOAT_FLAGS if prelude or flag != "-fsingle-precision-constant"]
    if prelude:
        flags += ["-include", str(HARNESS_DIRECTORY / "prelude.h")]
    flags.append(f"-I{HARNESS_DIRECTORY}")
    return flags + [f"-I{directory}" for directory in include_dirs]


def build_firmware(
    sources: Sequence[str | os.PathLike],
    include_dirs: Sequence[str | os.PathLike],
    out_dir: str | os.PathLike,
    precision: str,
    *,
    extra_flags: Sequence[str] = (),
    stack_size: int = DEFAULT_STACK_SIZE,
    prelude: bool = True,
) -> pathlib.Path:
    """Compile and link a firmware image of the harness around ``sources``.

    Parameters
    ----------
    sources : sequence of paths
        C (``.c``) or assembly (``.S``) files; together they define ``harness_step``
        and ``harness_signature`` (see ``firmware/qemu/harness.h``). Distinct file stems.
    include_dirs : sequence of paths
        Include folders for the C sources (the harness folder is added).
    out_dir : path
        Folder for the objects, their ``.su`` and ``.ci`` stack files, ``firmware.map``
        and ``firmware.elf``; created if missing.
    precision : {"float", "double"}
        The ``casadi_real`` of the sources. ``"float"`` adds ``-DHARNESS_FLOAT
        -Wdouble-promotion -Wfloat-conversion -fsingle-precision-constant`` (see ``prelude.h``).
    extra_flags : sequence of str
        More compiler flags for the C sources (e.g. ``-DNDEBUG``).
    stack_size : int
        Bytes reserved for the stack at the bottom of SRAM: a multiple of 8, from
        1 KiB to 1 MiB. A run that reaches it fails with exit code 7.
    prelude : bool
        Force-include ``prelude.h`` (and, for float, ``-fsingle-precision-constant``) into
        the C sources, as CasADi's raw output needs; False for sources that are clean
        C99 by themselves, such as the ``vrpguide export-c`` package.

    Returns
    -------
    pathlib.Path
        The ELF image, to pass to :func:`run_firmware`.
    """
    if int(stack_size) != stack_size or stack_size % 8 or not 1024 <= stack_size <= 1024 * 1024:
        raise ValueError(f"stack_size must be a multiple of 8 from 1024 to 1048576 bytes, got {stack_size!r}")
    tools = _tools()
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    all_sources = [HARNESS_DIRECTORY / name for name in HARNESS_SOURCES] + [pathlib.Path(s) for s in sources]
    c_flags = [*TARGET_FLAGS, *TARGET_ONLY_FLAGS, *_c_flags(precision, include_dirs, prelude), *extra_flags]
    c_flags.append(f"-DHARNESS_ICOUNT_SHIFT={ICOUNT_SHIFT}")
    objects = []
    for source, stem in zip(all_sources, _object_names(all_sources)):
        target = out_dir / f"{stem}.o"
        flags = c_flags if source.suffix == ".c" else TARGET_FLAGS
        _run([tools["gcc"], *flags, "-c", source, "-o", target])
        objects.append(target)
    image = out_dir / "firmware.elf"
    _run(
        [
            tools["gcc"],
            *TARGET_FLAGS,
            *LINK_FLAGS,
            "-T",
            HARNESS_DIRECTORY / "mps2_an386.ld",
            f"-Wl,--defsym=__stack_size={int(stack_size)}",
            f"-Wl,-Map={out_dir / 'firmware.map'}",
            *objects,
            "-lm",
            "-o",
            image,
        ]
    )
    return image


def build_calibration_firmware(out_dir: str | os.PathLike) -> pathlib.Path:
    """The image of ``calibration.S``: a step of exactly ``2 n + 4`` instructions for the input n (uint32).

    Also the harness alone, as a baseline for :func:`image_sizes`: its step uses no
    library code, no data and no stack.
    """
    return build_firmware([CALIBRATION_SOURCE], [], out_dir, "float")


def write_input_file(path: str | os.PathLike, inputs: np.ndarray, output_size: int, precision: str) -> None:
    """Write ``inputs`` (records x input_size) as the harness input file (header, then the records).

    The values are converted to the precision's type, little-endian.
    """
    dtype = _dtype(precision)
    inputs = np.asarray(inputs)
    if inputs.ndim != 2:
        raise ValueError(f"inputs must be 2-D (records, input_size), got shape {inputs.shape}")
    if int(output_size) != output_size or output_size < 0:
        raise ValueError(f"output_size must be a non-negative integer, got {output_size!r}")
    header = np.array([HARNESS_MAGIC, inputs.shape[0], inputs.shape[1], output_size, dtype.itemsize], dtype="<u4")
    with open(path, "wb") as file:
        file.write(header.tobytes())
        file.write(np.ascontiguousarray(inputs, dtype=dtype).tobytes())


def _read_records(path, records, size, dtype):
    values = np.fromfile(path, dtype=dtype)
    if values.size != records * size:
        raise FirmwareError(f"{path.name} holds {values.size} values, expected {records} x {size}")
    return values.reshape(records, size)


def run_firmware(
    image: str | os.PathLike, inputs: np.ndarray, output_size: int, precision: str, timeout: float = 60.0
) -> tuple[np.ndarray, dict]:
    """Run a firmware image under QEMU on each row of ``inputs``.

    Parameters
    ----------
    image : path
        An image of :func:`build_firmware`.
    inputs : ndarray, shape (records, input_size)
        At least one record; converted to the precision's type.
    output_size : int
        Elements of each output record.
    precision : {"float", "double"}
        The precision the image was built for.
    timeout : float
        Seconds of wall time before QEMU is stopped and FirmwareError raised.

    Returns
    -------
    outputs : ndarray, shape (records, output_size)
        What harness_step wrote (NaN where it wrote nothing).
    stats : dict
        ``min``, ``mean``, ``max`` of the instructions per call; ``per_call`` (int64
        array); ``status`` (int32 array, harness_step's return values);
        ``stack_peak_bytes`` (peak stack below main's frame during the calls, painted
        and read back: the deeper of the 24-byte timing frame plus harness_step, and
        the semihosting calls); ``console`` (the harness's printed summary).
    """
    dtype = _dtype(precision)
    inputs = np.asarray(inputs)
    if inputs.ndim != 2 or inputs.shape[0] < 1:
        raise ValueError(f"inputs must be 2-D (records >= 1, input_size), got shape {inputs.shape}")
    tools = _tools()
    records = inputs.shape[0]
    with tempfile.TemporaryDirectory(prefix="vrpguide-qemu-") as directory:
        work = pathlib.Path(directory)
        write_input_file(work / "harness_input.bin", inputs, output_size, precision)
        command = [
            tools["qemu"],
            "-M",
            MACHINE,
            "-display",
            "none",
            "-serial",
            "none",
            "-monitor",
            "none",
            "-chardev",
            f"file,id=console,path={work / 'console.txt'}",
            "-semihosting-config",
            "enable=on,target=native,chardev=console",
            "-icount",
            f"shift={ICOUNT_SHIFT},align=off,sleep=off",
            "-kernel",
            pathlib.Path(image).resolve(),
        ]
        try:
            result = subprocess.run(
                [str(part) for part in command],
                cwd=work,
                stdin=subprocess.DEVNULL,
                capture_output=True,
                text=True,
                timeout=timeout,
                check=False,
            )
        except subprocess.TimeoutExpired as error:
            raise FirmwareError(f"QEMU did not finish within {timeout} s: {' '.join(map(str, command))}") from error
        console = (work / "console.txt").read_text() if (work / "console.txt").exists() else ""
        if result.returncode != 0:
            meaning = EXIT_CODES.get(result.returncode, "unknown exit code")
            raise FirmwareError(f"QEMU exited with {result.returncode} ({meaning})\n{console}{result.stderr}")
        outputs = _read_records(work / "harness_output.bin", records, output_size, dtype)
        calls = _read_records(work / "harness_calls.bin", records, 2, np.dtype("<u4"))
    per_call = calls[:, 0].astype(np.int64)
    printed = re.search(r"instructions per call min (\d+) mean [\d.]+ max (\d+)", console)
    stack = re.search(r"stack peak bytes (\d+)", console)
    if printed is None or stack is None or (int(printed[1]), int(printed[2])) != (per_call.min(), per_call.max()):
        raise FirmwareError(f"the harness summary does not match its calls file:\n{console}")
    stats = {
        "min": int(per_call.min()),
        "mean": float(per_call.mean()),
        "max": int(per_call.max()),
        "per_call": per_call,
        "status": calls[:, 1].view(np.int32).copy(),
        "stack_peak_bytes": int(stack[1]),
        "console": console,
    }
    return outputs, stats


def build_host_program(
    sources: Sequence[str | os.PathLike],
    include_dirs: Sequence[str | os.PathLike],
    out_dir: str | os.PathLike,
    precision: str,
    prelude: bool = True,
) -> pathlib.Path:
    """Build ``sources`` with ``host_harness.c`` for the host (``$CC`` or ``cc``), with the target's C flags.

    ``prelude`` as for :func:`build_firmware`. Returns the program, to pass to :func:`run_host_program`.
    """
    compiler = compiled.find_compiler()  # $CC (which may carry arguments), else cc or gcc
    if compiler is None:
        raise FirmwareError("no host C compiler found ($CC, cc or gcc)")
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    program = out_dir / "host_harness"
    sources = [HARNESS_DIRECTORY / "host_harness.c", *sources]
    _run([*shlex.split(compiler), *_c_flags(precision, include_dirs, prelude), *sources, "-lm", "-o", program])
    return program


def run_host_program(
    program: str | os.PathLike, inputs: np.ndarray, output_size: int, precision: str, timeout: float = 60.0
) -> np.ndarray:
    """Run a program of :func:`build_host_program` on each row of ``inputs``; the outputs (records x output_size)."""
    dtype = _dtype(precision)
    inputs = np.asarray(inputs)
    if inputs.ndim != 2:
        raise ValueError(f"inputs must be 2-D (records, input_size), got shape {inputs.shape}")
    with tempfile.TemporaryDirectory(prefix="vrpguide-host-") as directory:
        work = pathlib.Path(directory)
        write_input_file(work / "input.bin", inputs, output_size, precision)
        _run([pathlib.Path(program).resolve(), work / "input.bin", work / "output.bin"], timeout=timeout)
        return _read_records(work / "output.bin", inputs.shape[0], output_size, dtype)


def image_sizes(image: str | os.PathLike) -> dict[str, int]:
    """Sizes in bytes of an image's (or an object file's) sections, from ``arm-none-eabi-size -A``.

    Returns
    -------
    dict
        ``text`` (code: .vectors, .text, .ARM.exidx, .ARM.extab, .init_array), ``rodata``,
        ``data``, ``bss``, ``stack`` (the reserved stack), ``flash`` = text + rodata + data
        (.data's initial values live in code memory), ``ram`` = data + bss + stack. A
        section ``.text.f`` of ``-ffunction-sections`` counts as ``.text``, and so on.
    """
    output = _run([_tools()["size"], "-A", image]).stdout
    sizes = dict.fromkeys(("text", "rodata", "data", "bss", "stack"), 0)
    for line in output.splitlines():
        fields = line.split()
        if len(fields) != 3 or not fields[1].isdigit():
            continue
        for category, names in _SECTION_CATEGORIES.items():
            if any(fields[0] == name or fields[0].startswith(name + ".") for name in names):
                sizes[category] += int(fields[1])
                break
    sizes["flash"] = sizes["text"] + sizes["rodata"] + sizes["data"]
    sizes["ram"] = sizes["data"] + sizes["bss"] + sizes["stack"]
    return sizes


_SU_LINE = re.compile(r"^(?P<where>.*):(?P<name>[^:\s]+)\t(?P<bytes>\d+)\t(?P<kind>\S+)$")
_CI_EDGE = re.compile(r'edge: \{ sourcename: "(?P<source>[^"]+)" targetname: "(?P<target>[^"]+)"')


def worst_stack_path(su_files: Sequence[str | os.PathLike], function: str) -> tuple[int, list[str], list[str]]:
    """The deepest call path from ``function`` through the compiled sources, by GCC's own stack data.

    Frame sizes come from the ``-fstack-usage`` files ``su_files``; calls from the
    ``-fcallgraph-info=su`` file (``.ci``) beside each, as :func:`build_firmware` writes them.

    Returns
    -------
    bytes : int
        The sum of the frames along the deepest path.
    path : list of str
        The functions along it, ``function`` first.
    external : list of str
        Functions called on some path whose frames are not in ``su_files`` (library
        code such as libm's sinf or libgcc's __aeabi_dmul; ``__indirect_call`` for calls
        through pointers): not counted, their stack shows in the painted stack peak
        of :func:`run_firmware`.
    """
    frames, calls = {}, {}
    for su_file in map(pathlib.Path, su_files):
        for line in su_file.read_text().splitlines():
            match = _SU_LINE.match(line)
            if match is None:
                continue
            if match["kind"] not in ("static", "dynamic,bounded"):
                raise ValueError(f"{match['name']} in {su_file} has an unbounded stack ({match['kind']})")
            frames[match["name"]] = max(frames.get(match["name"], 0), int(match["bytes"]))
        ci_file = su_file.with_suffix(".ci")
        if not ci_file.exists():
            raise ValueError(f"{ci_file} is missing: compile with -fcallgraph-info=su beside -fstack-usage")
        for match in _CI_EDGE.finditer(ci_file.read_text()):
            calls.setdefault(match["source"], set()).add(match["target"])
    if function not in frames:
        raise ValueError(f"function {function!r} is not in the stack usage files")
    external, deepest = set(), {}

    def depth(name, active):
        if name in active:
            raise ValueError(f"recursion through {name}: the stack has no static bound")
        if name not in deepest:
            best = (0, [])
            for callee in sorted(calls.get(name, ())):
                if callee in frames:
                    best = max(best, depth(callee, active | {name}), key=lambda item: item[0])
                else:
                    external.add(callee)
            deepest[name] = (frames[name] + best[0], [name, *best[1]])
        return deepest[name]

    total, path = depth(function, frozenset())
    return total, path, sorted(external)


def stack_usage(su_files: Sequence[str | os.PathLike], function: str) -> int:
    """Bytes of stack of the deepest call path from ``function`` (see :func:`worst_stack_path`)."""
    return worst_stack_path(su_files, function)[0]
