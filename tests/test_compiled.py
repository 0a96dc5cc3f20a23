"""The compiled library under faults: a damaged or foreign cache, no cache, unsafe compilers, bad arrays.

Each test reproduces one fault of issue 10 and checks the documented outcome: a
rebuild, a private build, the virtual machine after one notice, or a clear
error; never a crash.
"""

import fcntl
import math
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

import casadi as ca
import numpy as np
import pytest

from vrpguide import vehicles
from vrpguide.native import c_source, compiled
from vrpguide.simulation import scenario, simulate

ROOT = pathlib.Path(__file__).resolve().parent.parent
REMUS = vehicles.get("remus100")
requires_compiler = pytest.mark.skipif(compiled.find_compiler() is None, reason="no C compiler")

RUN = """
from vrpguide.simulation import scenario, simulate
case = scenario.builtin("paper-ideal").replace(duration=2.0)
run = simulate.simulate(case)
print(run.status, run.steps, type(simulate.engine(case.vehicle)).__name__)
"""
# As an installed package: no source checkout, so the cache folder comes from the environment.
INSTALLED = f"""
import pathlib
from vrpguide.native import compiled
compiled._source_checkout = lambda: None
compiled.generated_folder = lambda: pathlib.Path({str(ROOT)!r}) / "generated"
"""


def model_sources():
    """The C of the Remus 100 model alone: a library that compiles in about a second."""
    return {k: v for k, v in compiled.generated_sources("remus100").items() if k.startswith("vrpguide_remus100_model")}


def run_python(code, env, cwd=ROOT):
    environment = dict(env, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=environment, cwd=cwd)


def notices(stderr):
    return [line for line in stderr.splitlines() if line.startswith("vrpguide:")]


def base_environment(**changes):
    env = {k: v for k, v in os.environ.items() if k not in ("CC", "VRPGUIDE_BUILD_DIR", "XDG_CACHE_HOME")}
    env.update(changes)
    return {k: v for k, v in env.items() if v is not None}


def xdot_at(library):
    """``U`` of the model at u = 1 m/s: 1.0 (an independent closed form: U = |nu1|)."""
    return library["vrpguide_remus100_xdot"]([1.0] + [0.0] * 11, [0, 0, 1000], [0, 0, 0])[1][0, 0]


# --- a damaged or foreign cached library --------------------------------------------------------------------


@requires_compiler
@pytest.mark.parametrize(
    "damage",
    ["truncated", "empty", "other_library", "flipped_byte"],
)
def test_a_damaged_cached_library_is_removed_and_rebuilt_never_opened(tmp_path, damage, capfd):
    sources = model_sources()
    path = compiled.build(sources, tmp_path)
    data = path.read_bytes()
    if damage == "truncated":
        path.write_bytes(data[: len(data) // 2])  # as issue 10 did with head -c: SIGBUS when opened
    elif damage == "empty":
        path.write_bytes(b"")
    elif damage == "other_library":
        other = compiled.build({"vrpguide_other.c": "int vrpguide_other(void) { return 2; }\n"}, tmp_path)
        shutil.copyfile(other, path)
    else:
        path.write_bytes(data[:1000] + bytes([data[1000] ^ 1]) + data[1001:])
    assert compiled.verify(path) is not None
    with pytest.raises(compiled.LibraryError, match="is not opened"):
        compiled.load(path, ["vrpguide_remus100_xdot"])
    capfd.readouterr()
    rebuilt = compiled.build(sources, tmp_path)
    assert "is damaged" in capfd.readouterr().err
    assert compiled.verify(rebuilt) is None
    assert xdot_at(compiled.load(rebuilt, ["vrpguide_remus100_xdot"])) == 1.0


@requires_compiler
def test_a_library_renamed_to_another_key_is_refused_after_its_digest_is_forged(tmp_path):
    path = compiled.build(model_sources(), tmp_path)
    key = "0" * 20
    forged = tmp_path / "forged.so"
    shutil.copyfile(path, forged)
    renamed = tmp_path / f"libvrpguide-{key}-{compiled.library_digest(key, forged)}.so"
    forged.rename(renamed)
    assert compiled.verify(renamed) is None  # the digest holds, but the library was built for another key
    with pytest.raises(compiled.LibraryError, match="built for other sources"):
        compiled.load(renamed, ["vrpguide_remus100_xdot"])


@pytest.fixture(scope="module")
def filled_cache(tmp_path_factory):
    """A cache folder holding the Remus 100 library, built once by a real run."""
    if compiled.find_compiler() is None:
        pytest.skip("no C compiler")
    folder = tmp_path_factory.mktemp("filled_cache")
    first = run_python(RUN, base_environment(VRPGUIDE_BUILD_DIR=str(folder)))
    assert first.returncode == 0, first.stderr
    return folder


@pytest.mark.parametrize("damage", ["truncated", "empty"])
def test_every_later_run_heals_a_damaged_default_library(filled_cache, tmp_path, damage):
    """The reproducer: damage the cached library of a real run; the next runs rebuild it and run compiled."""
    cache = tmp_path / "cache"
    shutil.copytree(filled_cache, cache)
    env = base_environment(VRPGUIDE_BUILD_DIR=str(cache))
    assert list(cache.glob("libvrpguide-*.so"))
    changed = 0  # the libraries the damage changes (the small kernels are shorter than the truncation)
    for library in cache.glob("libvrpguide-*.so"):
        text = library.read_bytes()
        library.write_bytes(text[:40000] if damage == "truncated" else b"")
        changed += len(text) > (40000 if damage == "truncated" else 0)
    assert changed >= 1
    for attempt in range(2):
        result = run_python(RUN, env)
        assert result.returncode == 0, result.stderr
        assert result.stdout.split()[1:] == ["40", "Driver"]  # 2 s of periods, compiled
        damaged = [line for line in notices(result.stderr) if "is damaged" in line]
        assert len(damaged) == (changed if attempt == 0 else 0)


# --- no usable cache folder ---------------------------------------------------------------------------------


def test_an_empty_or_unset_home_gives_no_cache_folder(monkeypatch):
    monkeypatch.setattr(compiled, "_source_checkout", lambda: None)
    monkeypatch.delenv("VRPGUIDE_BUILD_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/cache")  # not absolute: ignored, as the XDG specification says
    monkeypatch.setenv("HOME", "")
    with pytest.raises(compiled.CacheError, match="HOME is empty or unset"):
        compiled.build_directory()
    monkeypatch.setenv("HOME", "~")
    with pytest.raises(compiled.CacheError):
        compiled.build_directory()
    monkeypatch.setenv("HOME", "/home/someone")
    assert compiled.build_directory() == pathlib.Path("/home/someone/.cache/vrpguide")
    monkeypatch.setenv("XDG_CACHE_HOME", "/var/cache/user")
    assert compiled.build_directory() == pathlib.Path("/var/cache/user/vrpguide")
    monkeypatch.setenv("VRPGUIDE_BUILD_DIR", "relative")
    assert compiled.build_directory() == pathlib.Path.cwd() / "relative"


@requires_compiler
@pytest.mark.parametrize("home", ["", None], ids=["HOME=''", "HOME unset"])
def test_without_a_home_folder_a_private_build_runs_and_the_working_directory_stays_empty(tmp_path, home):
    cwd = tmp_path / "work"
    cwd.mkdir()
    env = base_environment(HOME=home)
    code = INSTALLED + RUN
    if home is None:  # and no entry in the password database either (a container with an arbitrary uid)
        code = "import pwd\ndef _missing(uid):\n    raise KeyError(uid)\npwd.getpwuid = _missing\n" + code
    result = run_python(code, env, cwd=cwd)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split()[1:] == ["40", "Driver"]  # 2 s of periods, compiled
    lines = notices(result.stderr)  # for each library (the vehicle's, the run kernels'): no cache, a private build
    assert len(lines) == 4
    for reason, build in (lines[0:2], lines[2:4]):
        assert "no cache folder" in reason and "private temporary folder" in reason and "not kept" in build
    assert list(cwd.iterdir()) == []  # never ./~/.cache or ./.cache


@requires_compiler
def test_an_unusable_cache_folder_gives_a_private_build(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    cases = [blocker / "cache"]  # under a regular file: no user can create it
    if os.geteuid() != 0:  # a read-only folder stops everyone but root
        readonly = tmp_path / "readonly"
        readonly.mkdir()
        readonly.chmod(0o555)
        cases.append(readonly)
    for folder in cases:
        result = run_python(RUN, base_environment(VRPGUIDE_BUILD_DIR=str(folder)))
        assert result.returncode == 0, result.stderr
        assert result.stdout.split()[1:] == ["40", "Driver"]  # 2 s of periods, compiled
        assert "cannot be used" in notices(result.stderr)[0]


def test_a_cache_error_is_an_exception_of_its_own(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    if compiled.find_compiler() is None:
        pytest.skip("no C compiler")
    with pytest.raises(compiled.CacheError, match="cannot be used"):
        compiled.build(model_sources(), blocker / "cache")


# --- builds: killed, concurrent, first use ------------------------------------------------------------------


@requires_compiler
def test_a_build_killed_by_sigkill_leaves_no_folder_behind(tmp_path):
    env = base_environment(VRPGUIDE_BUILD_DIR=str(tmp_path), PYTHONPATH=str(ROOT))
    child = subprocess.Popen(
        [sys.executable, "-c", RUN],
        env=env,
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    deadline = time.monotonic() + 120
    while not list(tmp_path.glob("build-*/*.c")) and time.monotonic() < deadline:
        time.sleep(0.02)
    os.killpg(child.pid, signal.SIGKILL)  # the Python process and its compiler, mid-build
    child.communicate()
    assert list(tmp_path.glob("build-*")), "the build was not caught in the act"
    result = run_python(RUN, env)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split()[1:] == ["40", "Driver"]  # 2 s of periods, compiled
    assert not list(tmp_path.glob("build-*"))


def test_only_the_folders_of_dead_builds_are_removed(tmp_path):
    dead = tmp_path / "build-dead"
    (dead).mkdir()
    (dead / compiled.LOCK_FILE).write_text("")
    alive = tmp_path / "build-alive"
    alive.mkdir()
    lock = open(alive / compiled.LOCK_FILE, "w")
    fcntl.flock(lock, fcntl.LOCK_EX)  # a running build holds its lock
    young = tmp_path / "build-young-without-lock"
    young.mkdir()
    old = tmp_path / "build-old-without-lock"
    old.mkdir()
    past = time.time() - 2 * compiled.STALE_UNLOCKED_BUILD_S
    os.utime(old, (past, past))
    try:
        assert compiled.remove_stale_builds(tmp_path) == 2
        assert sorted(p.name for p in tmp_path.iterdir()) == ["build-alive", "build-young-without-lock"]
    finally:
        lock.close()
    assert compiled.remove_stale_builds(tmp_path) == 1  # its builder is gone now
    assert [p.name for p in tmp_path.iterdir()] == ["build-young-without-lock"]


@requires_compiler
def test_the_first_compile_prints_one_notice_and_the_cached_run_none(tmp_path):
    env = base_environment(VRPGUIDE_BUILD_DIR=str(tmp_path))
    command = [sys.executable, "-m", "vrpguide", "simulate", "paper-ideal", "--duration", "1", "--no-figures"]
    first = subprocess.run(command, capture_output=True, text=True, env=env, cwd=ROOT)
    assert first.returncode in (0, 1), first.stderr  # 1: a 1 s run does not complete its mission
    lines = notices(first.stderr)  # one per library: the vehicle's, then the run kernels' (inputs and metrics)
    assert len(lines) == 2 and lines[0].startswith("vrpguide: compiling the remus100 library") and "cached" in lines[0]
    assert lines[1].startswith("vrpguide: compiling the run kernels") and "cached" in lines[1]
    second = subprocess.run(command, capture_output=True, text=True, env=env, cwd=ROOT)
    assert second.returncode in (0, 1) and notices(second.stderr) == []


# --- compilers: what was tried, unsafe arithmetic ------------------------------------------------------------


def test_compiler_messages_say_what_was_tried(monkeypatch, tmp_path):
    monkeypatch.setenv("CC", "/nonexistent")
    with pytest.raises(compiled.BuildError, match="CC='/nonexistent' names '/nonexistent'"):
        compiled.build({"vrpguide_tiny.c": ""}, tmp_path)
    monkeypatch.setenv("CC", "gcc 'unbalanced")
    with pytest.raises(compiled.BuildError, match="cannot be split"):
        compiled.build({"vrpguide_tiny.c": ""}, tmp_path)
    monkeypatch.delenv("CC")
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(compiled.BuildError, match="CC is not set and neither cc nor gcc is on PATH"):
        compiled.build({"vrpguide_tiny.c": ""}, tmp_path)


def test_backend_compiled_without_a_compiler_fails_with_one_message(tmp_path):
    env = base_environment(CC="/nonexistent", VRPGUIDE_BUILD_DIR=str(tmp_path))
    command = [sys.executable, "-m", "vrpguide", "simulate", "paper-ideal", "--duration", "1", "--backend", "compiled"]
    result = subprocess.run(command + ["--no-figures"], capture_output=True, text=True, env=env, cwd=ROOT)
    assert result.returncode == 2
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, lines
    assert "backend 'compiled' is not available" in lines[0] and "/nonexistent" in lines[0]
    assert "virtual machine" not in result.stderr


UNSAFE = ["-ffast-math", "-Ofast", "-ffinite-math-only", "-fno-honor-nans", "-funsafe-math-optimizations"]


@pytest.mark.parametrize("flag", UNSAFE + ["-fp-model fast", "-fdenormal-fp-math=preserve-sign", "@options.txt"])
def test_a_compiler_command_that_breaks_ieee_arithmetic_is_refused(tmp_path, flag):
    with pytest.raises(compiled.BuildError, match="breaks IEEE 754 arithmetic"):
        compiled.build({"vrpguide_tiny.c": ""}, tmp_path, f"gcc -O2 {flag} -Wall")
    assert not list(tmp_path.iterdir())  # refused before anything is written


@pytest.mark.parametrize("flag", ["-O2", "-march=native", "-fdenormal-fp-math=ieee", "-fno-math-errno", "-g"])
def test_safe_compiler_options_pass(flag):
    assert compiled.unsafe_math_flag(f"gcc {flag}") is None
    assert compiled.unsafe_math_flag(f"cc -ffast-math {flag}") == "-ffast-math"


@requires_compiler
def test_cc_with_fast_math_falls_back_to_the_virtual_machine_and_keeps_subnormals(tmp_path):
    """The reproducer: CC="gcc -ffast-math" was accepted, dropped the NaN checks and set flush-to-zero."""
    code = RUN + "import sys\nprint('subnormals', sys.float_info.min / 2 > 0)\n"
    result = run_python(
        code, base_environment(CC=f"{compiled.find_compiler()} -ffast-math", VRPGUIDE_BUILD_DIR=str(tmp_path))
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.split()[1:] == ["40", "VirtualMachineEngine", "subnormals", "True"]
    lines = notices(result.stderr)
    assert len(lines) == 1 and "-ffast-math" in lines[0] and "virtual machine" in lines[0]


def _hidden_flags_compiler(tmp_path, flags):
    """A compiler wrapper that adds ``flags`` behind the command's back (as a misconfigured toolchain would)."""
    wrapper = tmp_path / "cc-wrapper"
    wrapper.write_text(f'#!/bin/sh\nexec {compiled.find_compiler()} {flags} "$@"\n')
    wrapper.chmod(0o755)
    return str(wrapper)


@requires_compiler
def test_a_compiler_in_fast_math_mode_behind_the_command_is_stopped_by_the_check_unit(tmp_path):
    compiler = _hidden_flags_compiler(tmp_path, "-ffast-math")
    with pytest.raises(compiled.BuildError, match="vrpguide needs IEEE 754 arithmetic"):
        compiled.build(model_sources(), tmp_path / "cache", compiler)


HIDE_MACROS = (
    "-U__FAST_MATH__ -U__FINITE_MATH_ONLY__ -U__ASSOCIATIVE_MATH__ -U__RECIPROCAL_MATH__ -U__NO_SIGNED_ZEROS__"
)


@requires_compiler
@pytest.mark.parametrize(
    "flags, finding",
    [("-ffinite-math-only", "NaN is not detected"), ("-ffast-math", "switched the process to flush-to-zero")],
)
def test_the_self_test_at_load_catches_broken_arithmetic_that_hides_its_macros(tmp_path, flags, finding):
    compiler = _hidden_flags_compiler(tmp_path, f"{flags} {HIDE_MACROS}")
    code = (
        "import sys\nfrom vrpguide.native import compiled\n"
        f"path = compiled.build({{'vrpguide_tiny.c': 'int vrpguide_tiny(void) {{ return 1; }}'}}, {str(tmp_path)!r}, "
        f"{compiler!r})\n"
        "try:\n    compiled.load(path, [])\n    print('loaded')\n"
        "except compiled.LibraryError as error:\n    print('refused:', error)\n"
        "print('subnormals', sys.float_info.min / 2 > 0)\n"
    )
    result = run_python(code, base_environment())
    assert result.returncode == 0, result.stderr
    assert "refused:" in result.stdout and finding in result.stdout
    assert result.stdout.splitlines()[-1] == "subnormals True"  # the process's mode was restored


@requires_compiler
def test_the_default_library_passes_its_self_test():
    library = compiled.default_library(REMUS)
    assert library is not None
    assert compiled.verify(library.path) is None
    assert library._cdll.vrpguide_ieee_self_test(math.nan, math.inf, sys.float_info.min) == 0


# --- arrays handed to C ------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def library():
    if compiled.find_compiler() is None:
        pytest.skip("no C compiler")
    return compiled.default_library(REMUS)


def test_a_read_only_memmap_output_is_refused_not_written(library, tmp_path):
    """The reproducer: a read-only np.memmap output buffer segfaulted the interpreter."""
    function = library["vrpguide_remus100_xdot"]
    buffer = tmp_path / "xdot.bin"
    np.zeros(12).tofile(buffer)
    read_only = np.memmap(buffer, dtype=np.float64, mode="r", shape=(12,))
    with pytest.raises(ValueError, match=r"output 0 \(xdot\) is read-only"):
        function.bind([np.ones(12), np.zeros(3), np.zeros(3)], [read_only, np.zeros(1)])


def test_read_only_inputs_are_accepted_and_never_written(library):
    function = library["vrpguide_remus100_xdot"]
    inputs = [np.array([1.0] + [0.0] * 11), np.array([0.1, -0.1, 1000.0]), np.zeros(3)]
    before = [a.copy() for a in inputs]
    for array in inputs:
        array.flags.writeable = False
    outputs = [np.zeros(12), np.zeros(1)]
    function.bind(inputs, outputs)()
    assert outputs[1][0] == 1.0  # U = |nu1| = 1 m/s
    for array, original in zip(inputs, before):
        np.testing.assert_array_equal(array, original)


def test_arrays_of_the_wrong_kind_are_refused(library):
    function = library["vrpguide_remus100_xdot"]
    x, ui, flow, out = np.zeros(12), np.zeros(3), np.zeros(3), [np.zeros(12), np.zeros(1)]
    with pytest.raises(ValueError, match="native byte order"):
        function.bind([x.astype(">f8"), ui, flow], out)
    with pytest.raises(ValueError, match="C-contiguous"):
        function.bind([np.zeros(24)[::2], ui, flow], out)
    with pytest.raises(ValueError, match="aligned"):
        raw = np.zeros(12 * 8 + 1, dtype=np.uint8)[1:].view(np.float64)
        function.bind([raw, ui, flow], out)
    with pytest.raises(ValueError, match="share memory"):
        function.bind([x, ui, flow], [x, np.zeros(1)])
    with pytest.raises(ValueError, match="share memory"):
        both = np.zeros(13)
        function.bind([x, ui, flow], [both[:12], both[11:12]])  # the two outputs overlap
    with pytest.raises(ValueError, match="real numbers"):
        function(x.astype(complex), ui, flow)


def test_call_refuses_a_shape_that_is_not_the_inputs(library):
    """The reproducer: a (4, 5) C-order array was read column-major as a 20-vector input."""
    native = library["vrpguide_remus100_xdot"]
    symbolic = REMUS.xdot_function()
    x = np.array([1.5, 0.1, 0.05, 0.01, 0.02, 0.03, 3.0, -2.0, 10.0, 0.05, 0.1, 0.2])
    ui, flow = np.array([0.05, -0.05, 1000.0]), np.array([0.3, 1.0, 0.0])
    with pytest.raises(ValueError, match=r"input 0 \(x\) has shape 12x1.*got \(3, 4\)"):
        native(x.reshape(3, 4), ui, flow)
    expected = np.array(symbolic(x, ui, flow)[0]).ravel()
    for shaped in (x, x.reshape(12, 1), x.reshape(1, 12)):
        np.testing.assert_array_equal(native(shaped, ui, flow)[0].ravel(), expected)


@requires_compiler
def test_a_matrix_input_is_read_by_index_as_casadi_does(tmp_path):
    """For a matrix input, a[i, j] is entry (i, j) whatever the array's memory order, as in CasADi itself."""
    a = ca.SX.sym("a", 4, 5)
    weights = ca.DM(np.arange(20.0).reshape(4, 5))
    function = ca.Function("vrpguide_matrix_test", [a], [ca.sum2(ca.sum1(a * weights)), a[1, 3]], ["a"], ["s", "e"])
    sources = c_source.casadi_source([function], "vrpguide_matrix_test")
    native = compiled.load(compiled.build(sources, tmp_path), ["vrpguide_matrix_test"])["vrpguide_matrix_test"]
    value = np.random.default_rng(3).normal(size=(4, 5))
    for array in (value, np.asfortranarray(value)):
        got = [v.ravel() for v in native(array)]
        want = [np.array(v).ravel() for v in function(array)]
        np.testing.assert_allclose(got[0], want[0], rtol=1e-14)
        assert got[1][0] == value[1, 3] == want[1][0]
    with pytest.raises(ValueError, match="has shape 4x5"):
        native(value.T)
    with pytest.raises(ValueError, match="has shape 4x5"):
        native(value.ravel())


def _driver_arguments(case, steps):
    """The arguments of one call of the time loop over ``steps`` periods of ``case`` (after ``x0``)."""
    return dict(
        inputs=simulate.exogenous_inputs(case, 0, steps),
        p=case.parameter_vector(),
        plant=case.plant_vector(),
        waypoints=np.ascontiguousarray(case.path.waypoints),
        continue_after_last=case.path.finish == "continue",
        first_leg=0,
    )


def test_the_driver_never_writes_its_inputs_even_read_only_ones(library):
    """The reproducer: a read-only x given to the driver was changed in place."""
    case = scenario.builtin("paper-ideal")
    driver = library.driver
    arguments = _driver_arguments(case, 50)
    x0 = case.initial_state()
    given = {"x0": x0, **{k: v for k, v in arguments.items() if isinstance(v, np.ndarray)}}
    before = {k: v.copy() for k, v in given.items()}
    for array in given.values():
        array.flags.writeable = False
    log = np.zeros((50, driver.log_size))
    chunk = driver.run(x0, **arguments, states=None, log=log, legs=None, workspace=driver.workspace())
    for name, array in given.items():
        np.testing.assert_array_equal(array, before[name], err_msg=name)
    # Independent of the C driver: the same 50 periods in the CasADi virtual machine.
    vm = simulate.engine(REMUS, "vm")
    reference = vm.run(
        case.initial_state(), **arguments, states=None, log=np.zeros_like(log), legs=None, workspace=vm.workspace()
    )
    assert (chunk.steps, chunk.status) == (reference.steps, reference.status) == (50, 0)
    np.testing.assert_allclose(chunk.state, reference.state, rtol=1e-12, atol=1e-12)


def test_the_driver_refuses_read_only_or_overlapping_outputs(library):
    case = scenario.builtin("paper-ideal")
    driver = library.driver
    arguments = _driver_arguments(case, 10)
    x0 = case.initial_state()
    log = np.zeros((10, driver.log_size))
    read_only = log.copy()
    read_only.flags.writeable = False
    with pytest.raises(ValueError, match="log is read-only"):
        driver.run(x0, **arguments, states=None, log=read_only, legs=None, workspace=driver.workspace())
    bad = dict(arguments, inputs=arguments["inputs"].ravel())
    with pytest.raises(ValueError, match="shape \\(n, 9\\)"):
        driver.run(x0, **bad, states=None, log=log, legs=None, workspace=driver.workspace())
    shared = np.zeros(10 * max(driver.state_size, driver.log_size))
    states = shared[: 10 * driver.state_size].reshape(10, -1)
    overlapping = shared[: 10 * driver.log_size].reshape(10, -1)
    with pytest.raises(ValueError, match="share memory"):
        driver.run(x0, **arguments, states=states, log=overlapping, legs=None, workspace=driver.workspace())
    parameters = np.zeros(10 * driver.log_size + driver.parameter_size)
    log_over_p = parameters[: 10 * driver.log_size].reshape(10, -1)
    arguments["p"] = parameters[-driver.parameter_size - 1 : -1]  # its first entry is the log's last one
    with pytest.raises(ValueError, match="log and p share memory"):
        driver.run(x0, **arguments, states=None, log=log_over_p, legs=None, workspace=driver.workspace())
