"""The saturating allocation in tricopter.c (airframes/tricopter/templates/allocation.in.c) indexes the derived matrix
A only by the names of airframes.tricopter.allocation_entries, rendered from the table that the derivation checks; a
structure the derivation does not have stops generation, naming the entry."""
import re
from dataclasses import replace

import pytest

from tririse.airframes.tricopter import allocation_entries as entries
from tririse.codegen.backend import C
from tririse.codegen.generate import generate
from tririse.derive import allocation


def test_the_c_names_each_entry_at_its_index_and_indexes_a_by_no_number(generated):
    c = generated.files["tricopter.c"]
    rendered = dict(re.findall(r"^  TRI_A_(\w+) = (\d+),? /\*", c, flags=re.M))
    assert rendered == {e.name: str(e.index) for e in entries.ENTRIES}
    # the template and the fragments it includes (airframes/tricopter/templates/allocation.in.c)
    template = "\n".join(C.template_texts().values())
    # A[16] declares the matrix; every read of an entry is by name
    assert re.findall(r"\bA\[(\d+)\]", template) and set(re.findall(r"\bA\[(\d+)\]", template)) == {"16"}
    assert all(f"A[TRI_A_{e.name}]" in c for e in entries.ENTRIES)


def test_generation_fails_naming_the_entry_where_the_declared_structure_is_not_the_derived(monkeypatch, paper_vehicle):
    table = {r: dict(c) for r, c in entries.REDUCED_ROWS.items()}
    table["tau_theta"]["b3"] = replace(entries.PITCH_B, column="f2")  # pitch per f2 is -l sin(alpha), not -k
    monkeypatch.setattr(allocation, "REDUCED_ROWS", table)
    with pytest.raises(RuntimeError, match=r"tau_theta's coefficient of b3 \(TRI_A_PITCH_B, A\[9\]\) is -k"):
        generate(paper_vehicle)
