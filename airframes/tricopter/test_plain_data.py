"""The airframe's facts are plain data: its modules import without sympy (the loaders, the bindings and the
numpy oracle read them without a derivation)."""
import subprocess
import sys


def test_the_airframe_imports_without_sympy():
    code = ("import sys; import tririse.airframes.tricopter.tables, tririse.airframes.tricopter.geometry, "
            "tririse.airframes.tricopter.vehicle, tririse.airframes.tricopter.allocation_entries; "
            "sys.exit('sympy' in sys.modules)")
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0
