"""Every command is one function that returns 0 (done) or 1 (a check failed) and raises every error, so that
bad input leaves through one handler (cli._run: one line on stderr, the --json report, exit 2); and each
parser entry names one of those functions."""
import ast
import inspect

import pytest

from tririse import bench_commands, check_commands, cli, codegen_commands, flight_commands

MODULES = (codegen_commands, check_commands, flight_commands, bench_commands, cli)


def _commands():
    sub = next(a for a in cli.parser()._actions if a.dest == "command")
    return {name: p.get_default("func") for name, p in sub.choices.items()}


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_no_command_returns_an_exit_code_other_than_0_or_1(module):
    commands = set(_commands().values())
    for name, fn in inspect.getmembers(module, inspect.isfunction):
        if fn not in commands:
            continue
        for node in ast.walk(ast.parse(inspect.getsource(fn))):
            if isinstance(node, ast.Return):
                codes = [n.value for n in ast.walk(node.value) if isinstance(n, ast.Constant)
                         and isinstance(n.value, int)]
                assert set(codes) <= {0, 1}, f"{module.__name__}.{name} returns {codes}: raise InputError instead"


def test_every_command_is_a_function_of_a_command_module():
    for name, fn in _commands().items():
        assert fn.__module__ in {m.__name__ for m in MODULES}, (name, fn.__module__)
