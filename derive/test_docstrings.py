"""The derivation's documentation stays true: every public function of the modules that derive the model
and the controller opens its docstring with the equation it implements ("Eq. (13)", "Eqs. (1), (8)"), or
says that the paper has none ("Not in the paper:"), and every generated function names its equations."""
import ast
import inspect
import re

import pytest

from tririse.derive import allocation, attitude_loop, dynamics, envelope, observer, position_loop, rotations

MODULES = (rotations, dynamics, allocation, position_loop, attitude_loop, envelope, observer)
OPENING = re.compile(r"^(Eqs?\. \(\d+\)|Not in the paper: )")


def _public_functions(module):
    tree = ast.parse(inspect.getsource(module))
    return [node for node in tree.body if isinstance(node, ast.FunctionDef) and not node.name.startswith("_")
            and not node.name.startswith("check_")]  # the checks state properties, each tested by name


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__.rsplit(".", 1)[-1])
def test_every_derivation_function_opens_with_its_equation(module):
    missing = [f"{node.name}: {(ast.get_docstring(node) or '').splitlines()[:1]}" for node in _public_functions(module)
               if not OPENING.match(ast.get_docstring(node) or "")]
    assert not missing, "\n".join(missing)


def test_every_generated_function_names_its_equations():
    from tririse.derive.controller import controller_functions
    from tririse.derive.model import model_functions

    for spec in model_functions() + controller_functions():
        assert OPENING.match(spec.eq), (spec.name, spec.eq)


def test_the_generated_form_of_eq24_carries_its_documentation():
    assert position_loop.staged_attitude.__doc__.startswith("Eq. (24) and its time derivative, as generated")
