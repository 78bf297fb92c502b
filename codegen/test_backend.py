"""The backend seam (codegen.backend): the backends render every template once, the C backend's files do
not depend on a wrapper's template, and a generation refuses backends that cannot print or that leave a
template unrendered."""
import dataclasses

import pytest

from tririse.codegen import backend
from tririse.codegen.backend import BACKENDS, CPP, C
from tririse.codegen.generate import all_functions, generate, input_hash
from tririse.codegen.outputs import AIRFRAMES, outputs


def test_the_backends_render_each_template_once():
    owned = [t for b in BACKENDS for t in b.templates]
    assert sorted(owned) == sorted(outputs().values())
    assert set(C.outputs()) | set(CPP.outputs()) == set(outputs()) and not set(C.outputs()) & set(CPP.outputs())


def test_the_c_files_hash_leaves_out_the_wrappers_template(paper_vehicle, monkeypatch):
    """A changed C++ template changes the wrapper's hash and no C file's, so the C stays byte-identical."""
    specs = all_functions()
    c_hash, cpp_hash = input_hash(specs, paper_vehicle), CPP.wrapped_hash("c")
    texts = backend.Backend.template_texts
    monkeypatch.setattr(backend.Backend, "template_texts",
                        lambda self: {k: v + "// edited" for k, v in texts(self).items()} if self is CPP
                        else texts(self))
    assert input_hash(specs, paper_vehicle) == c_hash
    assert CPP.wrapped_hash("c") != cpp_hash
    assert CPP.wrapped_hash("c") != CPP.wrapped_hash("another C hash")


def test_the_c_files_hash_covers_every_fragment_of_an_airframe():
    """tricopter.in.c includes the tricopter's hand-written C (airframes/tricopter/templates/): each fragment
    there is one of the C backend's template texts, so an edited fragment is a new input hash."""
    fragments = {p.relative_to(AIRFRAMES).as_posix() for p in AIRFRAMES.glob("*/templates/*.in.*")}
    assert {"tricopter/templates/allocation.in.c", "tricopter/templates/actuators.in.c"} <= fragments
    assert fragments <= set(C.template_texts())


def test_a_generation_needs_a_printing_backend_first_and_every_template(paper_vehicle):
    with pytest.raises(ValueError, match="prints no functions"):
        generate(paper_vehicle, backends=(CPP, C))
    with pytest.raises(ValueError, match="not each of the templates"):
        generate(paper_vehicle, backends=(C,))
    with pytest.raises(ValueError, match="not each of the templates"):
        generate(paper_vehicle, backends=(C, CPP, CPP))


def test_a_backends_own_variable_may_not_shadow_the_shared_context():
    shadowing = dataclasses.replace(CPP, context=lambda: {"param_fields": ()})
    with pytest.raises(ValueError, match="shadow the shared context"):
        shadowing.render(None, {"param_fields": ()}, "0" * 64)
