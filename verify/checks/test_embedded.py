"""The Cortex-M4F target: a clean single-precision cross build with no double arithmetic, its size
and stack, the processor-in-the-loop run on QEMU against the double reference, cppcheck, and the
float controller in closed loop."""
import re
import subprocess

import pytest

from tririse.core.paths import PAPER_SCENARIO, REPO
from tririse.sim import metrics
from tririse.sim.closed_loop import Harness
from tririse.sim.scenario import load_scenario
from tririse.toolchain.tools import ToolFailed
from tririse.verify.checks import embedded, embedded_build, embedded_cases, embedded_measure

#: Budgets for the library on the Cortex-M4F (-O2): flash, static RAM, and stack of one call (flash: the
#: exact saturating allocation of issue 15 took the library from 13.2 to 16.7 KB).
# .text: 20 KiB until the outer loop flew on the observer's estimate (18,848 B, then 20,352 B with the side force's
# inversion, now 21,980 B); issue 26 is to bring the step nearer its floor
TEXT_BUDGET, STACK_BUDGET = 24 * 1024, 1024


@pytest.fixture(scope="module")
def cross_object(generated_dir, tmp_path_factory):
    return embedded_build.cross_compile(generated_dir, tmp_path_factory.mktemp("arm"))


@pytest.fixture(scope="module")
def cases(paper_vehicle, generated_dir):
    s = load_scenario(PAPER_SCENARIO)
    return embedded_cases.make_cases(paper_vehicle, s, Harness(generated_dir).run(s))


def test_cross_build_references_no_double_helpers(cross_object):
    assert embedded_measure.double_helpers(cross_object) == set()
    assert {"sinf", "cosf"} <= embedded_measure.undefined_symbols(cross_object)


def test_the_readmes_list_of_called_functions_is_what_nm_finds(cross_object):
    """The README names every function the float build references, as `nm -u` of the cross-built object lists them."""
    text = " ".join((REPO / "README.md").read_text(encoding="utf-8").split())
    listed = re.search(r"then the object references only (.*?): `nm -u`", text)
    assert listed, "the README's sentence on the float build's references is gone"
    assert set(re.findall(r"`(\w+)`", listed.group(1))) == embedded_measure.undefined_symbols(cross_object)


def test_the_double_helper_check_can_fail(generated_dir, tmp_path):
    """A double literal slipped into the float build is caught by the compile (-Wdouble-promotion)
    or by nm (__aeabi_d*)."""
    header = (generated_dir / "tricopter.h").read_text()
    assert "#define TRI_C(x) x##f" in header
    (tmp_path / "tricopter.h").write_text(header.replace("#define TRI_C(x) x##f", "#define TRI_C(x) x", 1))
    (tmp_path / "tricopter.c").write_text((generated_dir / "tricopter.c").read_text())
    with pytest.raises(ToolFailed, match="double-promotion|float-conversion|conversion"):
        embedded_build.cross_compile(tmp_path, tmp_path / "build")


def test_library_fits_its_budget(cross_object):
    """... and the README states this commit's size and the budget."""
    sizes = embedded_measure.section_sizes(cross_object)
    assert sizes["data"] == 0 and sizes["bss"] == 0
    assert 0 < sizes["text"] < TEXT_BUDGET
    said = f"**.text {sizes['text']:,} B, .data 0 B, .bss 0 B** (the budget is {TEXT_BUDGET // 1024} KiB)"
    assert said in " ".join((REPO / "README.md").read_text(encoding="utf-8").split()), said


def test_static_stack_of_every_public_function(cross_object):
    stack = embedded_measure.static_stack(cross_object)
    assert set(stack) == set(embedded_measure.measured_functions())
    assert all(0 < s["worst_in_library"] < STACK_BUDGET for s in stack.values())
    # The step calls its three stages: its bound exceeds its own frame.
    assert stack["tri_controller_step"]["worst_in_library"] > stack["tri_controller_step"]["frame"]


@pytest.fixture(scope="module")
def target_output(generated_dir, cases, tmp_path_factory):
    """One run of the PIL program on QEMU with the instruction-counting plugin."""
    elf = embedded_build.build_target(generated_dir, tmp_path_factory.mktemp("pil"), cases)
    return embedded_measure.run_qemu(elf, plugin=embedded_build.build_plugin(tmp_path_factory.mktemp("plugin")))


@pytest.fixture(scope="module")
def pil_target(target_output, cases):
    return embedded_measure.parse(target_output.partition("plugin\n")[0], cases)


@pytest.fixture(scope="module")
def cost(target_output, cases):
    return embedded.cost_table(embedded_measure.parse_cost(target_output), cases.cost["step_law"])


def test_pil_on_qemu_matches_the_double_reference(pil_target):
    assert pil_target.ok, pil_target.worst
    assert pil_target.calls == 8 * 200 + 300


def test_measured_stack_on_the_target_fits(pil_target):
    assert set(pil_target.stack) == set(embedded_measure.measured_functions())
    assert all(0 < d < STACK_BUDGET for d in pil_target.stack.values()), pil_target.stack


def test_the_cost_table_has_every_public_function_and_every_kind_of_step(cost, generated_dir):
    """Every public function of the header is counted; the step's worst is over >= 1,000 inputs,
    which include saturated steps and every status the step can refuse with (after a refused init,
    init's)."""

    from tririse.airframes.tricopter.tables import STATUS_CODES

    public = set(re.findall(r"^(?:int|void) (tri_\w+)\(", (generated_dir / "tricopter.h").read_text(), re.M))
    rows = {(r["function"], r["cases"]): r for r in cost}
    assert {f for f, _ in rows} == public
    step = rows["tri_controller_step", "sampled inputs"]
    assert step["calls"] >= 1000
    unsaturated, saturated = rows["tri_controller_step", "unsaturated"], rows["tri_controller_step", "saturated"]
    assert unsaturated["calls"] >= 500 and saturated["calls"] >= 500
    assert step["cycles_worst"] == max(rows["tri_controller_step", kind]["cycles_worst"]
                                       for kind in ("unsaturated", "saturated", "refused", "servo_lag 30 ms"))
    assert unsaturated["instructions_typical"] < saturated["instructions_typical"]
    refusals = {c.name for c in STATUS_CODES} - {"OK"}
    assert set(rows["tri_controller_step", "refused"]["statuses"]) == refusals
    aware = rows["tri_controller_step", "servo_lag 30 ms"]
    assert aware["calls"] == embedded_cases.SERVO_AWARE_STEPS
    assert aware["instructions_typical"] > saturated["instructions_typical"]
    for r in cost:
        assert 0 < r["instructions_typical"] <= r["instructions_worst"] < r["cycles_worst"], r
        assert r["us_worst_at_168MHz"] == pytest.approx(r["cycles_worst"] / 168.0)


def test_the_readmes_cost_table_is_this_commits(cost):
    """Every row of the README's cost table on the Cortex-M4F is what a fresh run measures, to the instruction and
    the cycle."""
    rows = embedded.markdown_rows(cost)
    text = (REPO / "README.md").read_text(encoding="utf-8")
    readme = [line for line in text.splitlines() if re.match(r"\| `tri_\w+` \| (all sampled|unsaturated|saturated|"
                                                               r"refused|servo_lag)", line)]
    assert readme == rows, "the README's cost table is stale; replace its rows by:\n" + "\n".join(rows)


def test_the_cycle_model_times_each_kind_of_instruction(tmp_path):
    """m4_timing.c on instructions assembled by arm-none-eabi-as: class and cycles as the Cortex-M4
    TRM's tables give them (the choices of its header where they give a range)."""
    import ctypes

    from tririse.toolchain.build import STRICT_FLAGS
    from tririse.toolchain.tools import find_tool

    expected = [("adds r0, r1, r2", "alu", 1), ("add.w r0, r1, r2, lsl #2", "alu", 1), ("mul r0, r1, r0", "mul", 1),
                ("mla r0, r1, r2, r3", "mul", 2), ("sdiv r0, r1, r2", "div", 12), ("udiv r0, r1, r2", "div", 12),
                ("umull r0, r1, r2, r3", "mul", 1), ("ldr r0, [r1]", "load", 2), ("ldr.w r0, [r1, #1024]", "load", 2),
                ("str r0, [r1, #4]", "store", 2), ("str.w r0, [r1, #1024]", "store", 2),
                ("ldrd r0, r1, [r2]", "load", 3), ("push {r4, r5, r6, lr}", "store", 5),
                ("pop {r4, r5, r6, pc}", "load", 5), ("ldmia.w r0, {r1, r2, r3, r4, r5}", "load", 6),
                ("b .", "branch", 1), ("bl .", "branch", 1), ("bx lr", "branch", 1),
                ("vadd.f32 s0, s1, s2", "fp_arith", 1), ("vmul.f32 s0, s1, s2", "fp_arith", 1),
                ("vmla.f32 s0, s1, s2", "fp_mac", 3), ("vfma.f32 s0, s1, s2", "fp_mac", 3),
                ("vdiv.f32 s0, s1, s2", "fp_div_sqrt", 14), ("vsqrt.f32 s0, s1", "fp_div_sqrt", 14),
                ("vabs.f32 s0, s1", "fp_other", 1), ("vcvt.s32.f32 s0, s1", "fp_other", 1),
                ("vldr s0, [r0]", "fp_load", 2), ("vstr s0, [r0, #8]", "fp_store", 2),
                ("vpush {s16-s19}", "fp_store", 5), ("vpop {s16-s19}", "fp_load", 5), ("vmov r0, s0", "fp_move", 1),
                ("vmov.f32 s0, s1", "fp_other", 1), ("vmov r0, r1, d0", "fp_move", 2),
                ("vmrs APSR_nzcv, fpscr", "fp_move", 1), ("vcmp.f32 s0, s1", "fp_other", 1)]
    src = tmp_path / "insns.s"
    src.write_text(".syntax unified\n.thumb\n.fpu fpv4-sp-d16\n" + "\n".join(i for i, _, _ in expected) + "\n")
    subprocess.run(["arm-none-eabi-as", "-mcpu=cortex-m4", "-mthumb", str(src), "-o", str(tmp_path / "insns.o")],
                   check=True)
    subprocess.run(["arm-none-eabi-objcopy", "-O", "binary", "-j", ".text", str(tmp_path / "insns.o"),
                    str(tmp_path / "insns.bin")], check=True)
    code = (tmp_path / "insns.bin").read_bytes()
    lib_path = tmp_path / "m4_timing.so"
    subprocess.run([find_tool("gcc"), *STRICT_FLAGS, "-shared", "-fPIC", f"-I{embedded_build.PIL_DIR}",
                    str(embedded_build.PIL_DIR / "m4_timing.c"), "-o", str(lib_path)], check=True)
    lib = ctypes.CDLL(str(lib_path))
    got, at = [], 0
    for _ in expected:
        size = 4 if (code[at + 1] >> 3) in (0x1D, 0x1E, 0x1F) else 2  # a 32-bit Thumb-2 instruction
        klass = ctypes.c_int()
        cycles = lib.m4_cycles(code[at:at + size], size, ctypes.byref(klass))
        got.append((embedded_measure.CLASSES[klass.value], cycles))
        at += size
    assert got == [(k, c) for _, k, c in expected]


def test_same_program_on_the_host_in_float_agrees(generated_dir, cases, tmp_path):
    exe = embedded_build.build_host(generated_dir, tmp_path, cases)
    host = embedded_measure.parse(embedded_measure.run_host(exe), cases)
    assert host.ok, host.worst


def test_cppcheck_is_clean(generated_dir):
    embedded_measure.cppcheck(generated_dir)


def test_a_cppcheck_finding_is_a_tool_failure_naming_it(tmp_path):
    (tmp_path / "tricopter.c").write_text("int tri_planted(void);\nint tri_planted(void) {\n  int a[2] = {0, 0};\n"
                                          "  return a[2];\n}\n")
    with pytest.raises(ToolFailed, match=r"(?s)cppcheck \(-UTRI_SINGLE_PRECISION\) failed:.*arrayIndexOutOfBounds"):
        embedded_measure.cppcheck(tmp_path)


def test_float_controller_in_closed_loop_meets_the_papers_bounds(generated_dir):
    s = load_scenario(PAPER_SCENARIO)
    m = metrics.compute(s, Harness(generated_dir, controller="float").run(s))
    assert metrics.passes_paper_claims(m) == [], m


def test_the_readme_firmware_example_builds_for_the_target(generated_dir, tmp_path):
    from tririse.core.paths import REPO

    embedded_build.cross_compile(generated_dir, tmp_path, source=REPO / "examples" / "firmware_loop.c")


def test_cmake_cross_builds_the_float_library(generated_dir, tmp_path):
    """The generated CMakeLists.txt with an arm-none-eabi toolchain and TRI_SINGLE_PRECISION=ON."""
    import shutil

    cmake = shutil.which("cmake")
    assert cmake, "cmake is not installed (Debian: apt-get install cmake)"
    flags = " ".join((*embedded_build.CPU_FLAGS, "-Wall", "-Wextra", "-Werror", "-Wdouble-promotion"))
    subprocess.run([cmake, "-S", str(generated_dir), "-B", str(tmp_path), "-DCMAKE_SYSTEM_NAME=Generic",
                    "-DCMAKE_C_COMPILER=arm-none-eabi-gcc", "-DCMAKE_TRY_COMPILE_TARGET_TYPE=STATIC_LIBRARY",
                    "-DTRI_SINGLE_PRECISION=ON", "-DCMAKE_BUILD_TYPE=Release", f"-DCMAKE_C_FLAGS={flags}"],
                   check=True, capture_output=True)
    subprocess.run([cmake, "--build", str(tmp_path)], check=True, capture_output=True)
    lib = tmp_path / "libtricopter.a"
    assert lib.exists() and embedded_measure.double_helpers(lib) == set()
