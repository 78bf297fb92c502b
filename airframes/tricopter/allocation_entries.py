"""The entries of the allocation matrix A that the saturating allocation reads, by name, and the
structure of Eq. (3) it relies on.

A is tri_allocation_matrix's: w = (T, tau_phi, tau_theta, tau_psi) = A (f1, f2, a3, b3), row-major
4x4, a3 = f3 cos(delta), b3 = f3 sin(delta).  The allocation works in (u, v, a3, b3), u = f1 + f2,
v = f1 - f2 (derive.allocation.reduced_rows), where by the front motors' mirror symmetry each row's
coefficients are 0, 1 or one entry of A (``REDUCED_ROWS``).  derive.allocation.matrix_entries checks
that table against the derived A (generation fails naming the entry that breaks it); codegen renders
each entry as TRI_A_<name>, its flat index, into tricopter.c; the numpy oracle indexes its own A with
``Entry.at``.  Plain data, as core is: the oracle reads it without importing derive/.
"""
from __future__ import annotations

from dataclasses import dataclass

#: The rows of A: the wrench.
ROWS = ("T", "tau_phi", "tau_theta", "tau_psi")
#: The columns of A: the front thrusts and the tail thrust's z_B and -y_B components [N].
COLUMNS = ("f1", "f2", "a3", "b3")
#: The saturating allocation's variables [N]: the front sum u, the front difference v, the tail's (a3, b3).
VARIABLES = ("u", "v", "a3", "b3")


@dataclass(frozen=True)
class Entry:
    """One entry of A the allocation reads: TRI_A_<name> in the C.  ``sign``: the sign the allocation
    relies on for every valid vehicle (alpha in (0, pi/2), positive lengths), +1 or -1; 0 if none."""

    name: str
    row: str
    column: str
    sign: int
    doc: str

    @property
    def at(self) -> tuple[int, int]:
        """(row, column) of A."""
        return ROWS.index(self.row), COLUMNS.index(self.column)

    @property
    def index(self) -> int:
        """The entry's index in the row-major A of the C."""
        row, column = self.at
        return row * len(COLUMNS) + column


ROLL_V = Entry("ROLL_V", "tau_phi", "f1", 1, "tau_phi per v [m]: the front motors' lever l cos(alpha)")
PITCH_U = Entry("PITCH_U", "tau_theta", "f1", -1, "tau_theta per u [m]: -l sin(alpha), the front motors ahead")
PITCH_A = Entry("PITCH_A", "tau_theta", "a3", 1, "tau_theta per a3 [m]: the tail's lever l3")
PITCH_B = Entry("PITCH_B", "tau_theta", "b3", 0, "tau_theta per b3 [m]: the tail's reaction torque, -k")
YAW_U = Entry("YAW_U", "tau_psi", "f1", 0, "tau_psi per u [m]: the front rotors' reaction torque, -k")
YAW_A = Entry("YAW_A", "tau_psi", "a3", 0, "tau_psi per a3 [m]: the tail's reaction torque, k")
YAW_B = Entry("YAW_B", "tau_psi", "b3", 0, "tau_psi per b3 [m]: the tail's side force on its lever, l3")

#: Every entry the allocation reads, in the order the C declares them.
ENTRIES = (ROLL_V, PITCH_U, PITCH_A, PITCH_B, YAW_U, YAW_A, YAW_B)

#: Each row's coefficient of each variable: structurally 0, exactly 1, or an entry of A.  So
#: T = u + a3, tau_phi = ROLL_V v, tau_theta = PITCH_U u + PITCH_A a3 + PITCH_B b3 and
#: tau_psi = YAW_U u + YAW_A a3 + YAW_B b3: roll fixes v, the other three rows act on (u, a3, b3).
REDUCED_ROWS: dict[str, dict[str, int | Entry]] = {
    "T": {"u": 1, "v": 0, "a3": 1, "b3": 0},
    "tau_phi": {"u": 0, "v": ROLL_V, "a3": 0, "b3": 0},
    "tau_theta": {"u": PITCH_U, "v": 0, "a3": PITCH_A, "b3": PITCH_B},
    "tau_psi": {"u": YAW_U, "v": 0, "a3": YAW_A, "b3": YAW_B},
}
