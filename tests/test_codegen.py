"""Generated C: byte-identical regeneration, no stray symbols, compiled equal to the SX virtual machine."""

import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest

import codegen.__main__ as codegen_main
from samplers import edge_cases, sample
from vrpguide import c_source, compiled, parameters, registry

ROOT = pathlib.Path(__file__).resolve().parent.parent
GENERATED = ROOT / "generated"


@pytest.fixture(scope="module")
def expected_files():
    return c_source.library_source()


def test_generated_folder_is_up_to_date(expected_files):
    messages = codegen_main.compare(expected_files, GENERATED)
    assert not messages, "\n".join(messages) + "\ngenerated/ is stale: run `python -m codegen` and commit it"


def test_every_registry_entry_is_generated(expected_files):
    text = "".join(expected_files.values())
    for entry in registry.entries():
        assert entry.name.startswith("vrpguide_")
        assert f"int {entry.name}(const casadi_real** arg" in expected_files[f"vrpguide_{entry.module}.c"]
    assert "vrpguide_simulate(" in text


def test_generated_files_carry_the_preamble_and_no_machine_details(expected_files):
    for name, text in expected_files.items():
        assert text.startswith("/* vrpguide generated code: do not edit.\n"), name
        assert "Regenerate: python -m codegen" in text and "CasADi 3.8.2" in text
        assert str(ROOT) not in text and "/home/" not in text and "/tmp/" not in text
        assert "__DATE__" not in text and "__TIME__" not in text
    assert "Source: vrpguide/closed_loop.py" in expected_files["vrpguide_closed_loop.c"]


def test_regeneration_is_byte_identical_in_a_fresh_process(tmp_path):
    subprocess.run([sys.executable, "-m", "codegen", "--out", str(tmp_path)], cwd=ROOT, check=True, capture_output=True)
    for path in GENERATED.glob("*.[ch]"):
        assert (tmp_path / path.name).read_bytes() == path.read_bytes(), path.name


def test_check_names_stale_and_missing_files(tmp_path):
    for path in GENERATED.glob("*.[ch]"):
        shutil.copy(path, tmp_path / path.name)
    ok = subprocess.run(
        [sys.executable, "-m", "codegen", "--check", "--out", str(tmp_path)], cwd=ROOT, capture_output=True, text=True
    )
    assert ok.returncode == 0, ok.stdout
    with open(tmp_path / "vrpguide_guidance.c", "a") as stale:
        stale.write("/* edited */\n")
    (tmp_path / "vrpguide_lyapunov.h").unlink()
    result = subprocess.run(
        [sys.executable, "-m", "codegen", "--check", "--out", str(tmp_path)], cwd=ROOT, capture_output=True, text=True
    )
    assert result.returncode == 1
    assert "stale: vrpguide_guidance.c" in result.stdout and "missing: vrpguide_lyapunov.h" in result.stdout
    assert "run `python -m codegen`" in result.stdout


def test_flags_never_use_fast_math():
    assert "-ffast-math" not in compiled.FLAGS and "-Ofast" not in compiled.FLAGS
    assert {"-Wall", "-Wextra", "-Werror", "-std=c99", "-O3"} <= set(compiled.FLAGS)


requires_compiler = pytest.mark.skipif(compiled.find_compiler() is None, reason="no C compiler")


@pytest.fixture(scope="module")
def library():
    return compiled.default_library()


@requires_compiler
def test_only_vrpguide_symbols_are_exported(library):
    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("nm not available")
    listing = subprocess.run(
        [nm, "-D", "--defined-only", str(library.path)], capture_output=True, text=True, check=True
    )
    symbols = [line.split()[-1] for line in listing.stdout.splitlines() if line.strip()]
    assert symbols and all(s.startswith("vrpguide_") for s in symbols), [
        s for s in symbols if not s.startswith("vrpguide_")
    ]


@requires_compiler
def test_library_is_cached_by_content_hash(tmp_path):
    sources = compiled.generated_sources()
    small = {k: v for k, v in sources.items() if k.startswith("vrpguide_remus100")}
    first = compiled.build(small, tmp_path)
    assert compiled.build(small, tmp_path) == first
    changed = dict(small)
    changed["vrpguide_remus100.c"] += "\n/* another version */\n"
    assert compiled.build(changed, tmp_path) != first


@requires_compiler
def test_concurrent_builds_of_one_library_agree(tmp_path):
    import concurrent.futures

    sources = {k: v for k, v in compiled.generated_sources().items() if k.startswith("vrpguide_remus100")}
    with concurrent.futures.ThreadPoolExecutor(3) as pool:
        paths = list(pool.map(lambda _: compiled.build(sources, tmp_path), range(3)))
    assert len(set(paths)) == 1 and paths[0].exists()
    assert not list(tmp_path.glob("build-*"))  # no temporary folder left behind
    library = compiled.load(paths[0], ["vrpguide_remus100_xdot"])
    assert library["vrpguide_remus100_xdot"]([1.0] + [0.0] * 11, [0, 0, 1000], [0, 0, 0])[1][0, 0] == 1.0


@requires_compiler
def test_a_compiler_command_with_arguments(tmp_path):
    compiler = compiled.find_compiler()
    sources = {"vrpguide_tiny.c": "int vrpguide_tiny(void) { return 1; }\n"}
    plain = compiled.build(sources, tmp_path, compiler)
    with_flag = compiled.build(sources, tmp_path, f"{compiler} -DVRPGUIDE_UNUSED=1")
    assert plain != with_flag and with_flag.exists()


@requires_compiler
def test_bindings_have_their_own_buffers(library):
    function = library["vrpguide_remus100_xdot"]
    x1, x2 = np.array([1.0] + [0.0] * 11), np.array([2.0] + [0.0] * 11)
    ui, flow = np.array([0.0, 0.0, 1000.0]), np.zeros(3)
    out1, out2 = [np.zeros(12), np.zeros(1)], [np.zeros(12), np.zeros(1)]
    first = function.bind([x1, ui, flow], out1)
    second = function.bind([x2, ui, flow], out2)
    first()
    second()
    assert out1[1][0] == 1.0 and out2[1][0] == 2.0
    with pytest.raises(ValueError, match="must hold 12 entries"):
        function.bind([np.zeros(2), ui, flow], out1)
    with pytest.raises(ValueError, match="float64"):
        function.bind([x1.astype(np.float32), ui, flow], out1)


@requires_compiler
def test_a_compile_error_is_reported(tmp_path):
    with pytest.raises(compiled.BuildError, match="failed"):
        compiled.build({"broken.c": "int f(void) { return }\n"}, tmp_path)


@requires_compiler
@pytest.mark.parametrize("entry", registry.entries(), ids=lambda e: e.name)
def test_compiled_equals_the_virtual_machine(entry, library, rng):
    layout = parameters.ParameterLayout()
    function = registry.functions(layout)[entry.name]
    native = library[entry.name]
    names = function.name_in()
    sizes = [function.nnz_in(k) for k in range(function.n_in())]
    points = [[sample(n, s, rng, layout) for n, s in zip(names, sizes)] for _ in range(100)]
    for k, (n, s) in enumerate(zip(names, sizes)):
        for case in edge_cases(n, s, layout):
            point = [sample(m, t, rng, layout) for m, t in zip(names, sizes)]
            point[k] = case
            points.append(point)
    for point in points:
        expected = [np.array(v, dtype=float).ravel() for v in function(*point)]
        got = [v.ravel() for v in native(*point)]
        for e, g in zip(expected, got):
            assert np.all(np.isfinite(g))
            np.testing.assert_allclose(g, e, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(e).max()))
