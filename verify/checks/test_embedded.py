"""The Cortex-M4F target: a clean single-precision cross build with no double arithmetic, its size
and stack, the processor-in-the-loop run on QEMU against the double reference, cppcheck, and the
float controller in closed loop."""
import subprocess

import pytest

from tririse.core.paths import PAPER_SCENARIO
from tririse.verify.checks import embedded
from tririse.sim import metrics
from tririse.sim.closed_loop import Harness
from tririse.sim.scenario import load_scenario

#: Budgets for the library on the Cortex-M4F (-O2): flash, static RAM, and stack of one call (flash: the
#: exact saturating allocation of issue 15 took the library from 13.2 to 16.7 KB).
TEXT_BUDGET, STACK_BUDGET = 20 * 1024, 1024


@pytest.fixture(scope="module")
def cross_object(generated_dir, tmp_path_factory):
    return embedded.cross_compile(generated_dir, tmp_path_factory.mktemp("arm"))


@pytest.fixture(scope="module")
def cases(paper_vehicle):
    return embedded.make_cases(paper_vehicle, load_scenario(PAPER_SCENARIO))


def test_cross_build_references_no_double_helpers(cross_object):
    assert embedded.double_helpers(cross_object) == set()
    assert {"sinf", "cosf"} <= embedded.undefined_symbols(cross_object)


def test_the_double_helper_check_can_fail(generated_dir, tmp_path):
    """A double literal slipped into the float build is caught by the compile (-Wdouble-promotion)
    or by nm (__aeabi_d*)."""
    header = (generated_dir / "tricopter.h").read_text()
    assert "#define TRI_C(x) x##f" in header
    (tmp_path / "tricopter.h").write_text(header.replace("#define TRI_C(x) x##f", "#define TRI_C(x) x", 1))
    (tmp_path / "tricopter.c").write_text((generated_dir / "tricopter.c").read_text())
    with pytest.raises(RuntimeError, match="double-promotion|float-conversion|conversion"):
        embedded.cross_compile(tmp_path, tmp_path / "build")


def test_library_fits_its_budget(cross_object):
    sizes = embedded.section_sizes(cross_object)
    assert sizes["data"] == 0 and sizes["bss"] == 0
    assert 0 < sizes["text"] < TEXT_BUDGET


def test_static_stack_of_every_public_function(cross_object):
    stack = embedded.static_stack(cross_object)
    assert set(stack) == set(embedded.measured_functions())
    assert all(0 < s["worst_in_library"] < STACK_BUDGET for s in stack.values())
    # The step calls its three stages: its bound exceeds its own frame.
    assert stack["tri_controller_step"]["worst_in_library"] > stack["tri_controller_step"]["frame"]


@pytest.fixture(scope="module")
def pil_target(generated_dir, cases, tmp_path_factory):
    elf = embedded.build_target(generated_dir, tmp_path_factory.mktemp("pil"), cases)
    return embedded.parse(embedded.run_qemu(elf), cases)


def test_pil_on_qemu_matches_the_double_reference(pil_target):
    assert pil_target.ok, pil_target.worst
    assert pil_target.calls == 8 * 200 + 300


def test_measured_stack_on_the_target_fits(pil_target):
    assert set(pil_target.stack) == set(embedded.measured_functions())
    assert all(0 < d < STACK_BUDGET for d in pil_target.stack.values()), pil_target.stack


def test_same_program_on_the_host_in_float_agrees(generated_dir, cases, tmp_path):
    exe = embedded.build_host(generated_dir, tmp_path, cases)
    host = embedded.parse(embedded.run_host(exe), cases)
    assert host.ok, host.worst


def test_cppcheck_is_clean(generated_dir):
    embedded.cppcheck(generated_dir)


def test_float_controller_in_closed_loop_meets_the_papers_bounds(generated_dir):
    s = load_scenario(PAPER_SCENARIO)
    m = metrics.compute(s, Harness(generated_dir, controller="float").run(s))
    assert metrics.passes_paper_claims(m) == [], m


def test_the_readme_firmware_example_builds_for_the_target(generated_dir, tmp_path):
    from tririse.core.paths import REPO

    embedded.cross_compile(generated_dir, tmp_path, source=REPO / "examples" / "firmware_loop.c")


def test_cmake_cross_builds_the_float_library(generated_dir, tmp_path):
    """The generated CMakeLists.txt with an arm-none-eabi toolchain and TRI_SINGLE_PRECISION=ON."""
    import shutil

    cmake = shutil.which("cmake")
    assert cmake, "cmake is not installed (Debian: apt-get install cmake)"
    flags = " ".join((*embedded.CPU_FLAGS, "-Wall", "-Wextra", "-Werror", "-Wdouble-promotion"))
    subprocess.run([cmake, "-S", str(generated_dir), "-B", str(tmp_path), "-DCMAKE_SYSTEM_NAME=Generic",
                    "-DCMAKE_C_COMPILER=arm-none-eabi-gcc", "-DCMAKE_TRY_COMPILE_TARGET_TYPE=STATIC_LIBRARY",
                    "-DTRI_SINGLE_PRECISION=ON", "-DCMAKE_BUILD_TYPE=Release", f"-DCMAKE_C_FLAGS={flags}"],
                   check=True, capture_output=True)
    subprocess.run([cmake, "--build", str(tmp_path)], check=True, capture_output=True)
    lib = tmp_path / "libtricopter.a"
    assert lib.exists() and embedded.double_helpers(lib) == set()
