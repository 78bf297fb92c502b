"""run_tool: the one way a check runs a program; a failure is ToolFailed with the program's own words."""
import sys

import pytest

from tririse.toolchain.tools import CompilerMissing, ToolFailed, find_tool, run_tool


def test_a_failing_tool_raises_with_its_output_and_exit_status():
    with pytest.raises(ToolFailed, match=r"(?s)frobnicating failed:\n.*out here.*err here.*\(exit status 3\)"):
        run_tool([sys.executable, "-c", "import sys; print('out here'); sys.stderr.write('err here'); sys.exit(3)"],
                 what="frobnicating")


def test_without_check_a_non_zero_exit_is_returned_not_raised():
    proc = run_tool([sys.executable, "-c", "import sys; print('found'); sys.exit(7)"], check=False)
    assert proc.returncode == 7 and proc.stdout == "found\n"


def test_a_tool_that_outlives_its_time_is_a_failure_even_unchecked():
    with pytest.raises(ToolFailed, match="did not finish within 0.5 s"):
        run_tool([sys.executable, "-c", "import time; time.sleep(30)"], check=False, timeout=0.5)


def test_a_missing_tool_names_its_debian_package():
    with pytest.raises(CompilerMissing, match=r"'arm-none-eabi-nowhere' is not installed.*apt-get install"):
        run_tool(["arm-none-eabi-nowhere", "--version"])
    with pytest.raises(CompilerMissing, match="apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi"):
        import shutil
        real = shutil.which
        try:
            shutil.which = lambda name, *a, **k: None
            find_tool("arm-none-eabi-gcc")
        finally:
            shutil.which = real
