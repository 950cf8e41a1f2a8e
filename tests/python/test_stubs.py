"""The hand-written stubs (`_diarc.pyi`, `__init__.pyi`) agree with the native module: same
names, same parameters and defaults, so type checkers and IDEs see the real API."""

from __future__ import annotations

import ast
import inspect
import pathlib

import pytest

import diarc
from diarc import _diarc

PACKAGE = pathlib.Path(diarc.__file__).parent
STUB_ONLY = {"PayloadSplit", "_Vec3", "_Array"}


def stub(name: str) -> ast.Module:
    path = PACKAGE / name
    assert path.exists(), f"{path} is not installed with the package"
    return ast.parse(path.read_text())


def stub_functions() -> dict[str, ast.FunctionDef]:
    return {n.name: n for n in stub("_diarc.pyi").body if isinstance(n, ast.FunctionDef)}


def stub_classes() -> dict[str, ast.ClassDef]:
    return {n.name: n for n in stub("_diarc.pyi").body if isinstance(n, ast.ClassDef)}


def runtime_names() -> set[str]:
    return {n for n in dir(_diarc) if not n.startswith("__") or n == "__version__"}


def test_stub_names_match_the_native_module():
    declared = set(stub_functions()) | set(stub_classes()) | {"__version__"}
    assert declared - STUB_ONLY == runtime_names() - {"_diarc"}


def test_package_all_matches_init_stub():
    init = stub("__init__.pyi")
    (assign,) = [n for n in init.body if isinstance(n, ast.Assign)]
    assert ast.literal_eval(assign.value) == diarc.__all__


def params(node: ast.FunctionDef) -> list[tuple[str, str | None]]:
    args = node.args.args
    defaults = [None] * (len(args) - len(node.args.defaults)) + [
        ast.unparse(d) for d in node.args.defaults
    ]
    return [(a.arg, d) for a, d in zip(args, defaults) if a.arg != "self"]


def runtime_params(fn) -> list[tuple[str, str | None]]:
    sig = inspect.signature(fn)
    return [
        (p.name, None if p.default is inspect.Parameter.empty else repr(p.default))
        for p in sig.parameters.values()
    ]


@pytest.mark.parametrize("name", sorted(set(stub_functions())))
def test_function_signatures_match(name):
    assert params(stub_functions()[name]) == runtime_params(getattr(_diarc, name))


@pytest.mark.parametrize("name", ["default", "from_urdf", "from_urdf_file", "default_urdf"])
def test_model_constructor_signatures_match(name):
    methods = {n.name: n for n in stub_classes()["Model"].body if isinstance(n, ast.FunctionDef)}
    assert params(methods[name]) == runtime_params(getattr(diarc.Model, name))


def test_model_properties_match():
    body = stub_classes()["Model"].body
    declared = {
        n.name
        for n in body
        if isinstance(n, ast.FunctionDef)
        and any(ast.unparse(d) == "property" for d in n.decorator_list)
    }
    runtime = {
        n for n, v in vars(diarc.Model).items() if inspect.isdatadescriptor(v) and n[0] != "_"
    }
    assert declared == runtime
