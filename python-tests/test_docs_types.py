"""The stubs cover everything public with the implementation's parameters, and every public
function and method has a docstring example (the examples run in test_dual_euler and
test_dask through doctest)."""

import ast
import inspect
import pathlib

import pytest

import dual_euler

PKG = pathlib.Path(dual_euler.__file__).parent


def stub(name):
    """{function or Class.method: [parameter names]} and the stub's top-level names."""
    tree = ast.parse((PKG / name).read_text())
    out, names = {}, set()

    def params(f):
        a = f.args
        return [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs] + (
            [a.vararg.arg] if a.vararg else []) + ([a.kwarg.arg] if a.kwarg else [])

    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            out[node.name] = params(node)
            names.add(node.name)
        elif isinstance(node, ast.ClassDef):
            names.add(node.name)
            for f in node.body:
                if isinstance(f, ast.FunctionDef):
                    out[f"{node.name}.{f.name}"] = params(f)
        elif isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
    return out, names


def public(module):
    """{function or Class.method: callable} of a module's __all__."""
    out = {}
    for name in module.__all__:
        obj = getattr(module, name)
        if inspect.isclass(obj):
            if issubclass(obj, tuple):
                continue
            for m, f in vars(obj).items():
                if (not m.startswith("_") or m == "__init__") and callable(getattr(obj, m)):
                    out[f"{name}.{m}"] = getattr(obj, m)
        elif callable(obj):
            out[name] = obj
    return out


def signature_params(f):
    return [p for p in inspect.signature(f).parameters]


def test_the_stub_covers_everything_public_with_the_same_parameters():
    functions, names = stub("__init__.pyi")
    assert set(dual_euler.__all__) <= names | {"__version__"}, set(dual_euler.__all__) - names
    for key, f in public(dual_euler).items():
        assert key in functions, f"{key} missing from __init__.pyi"
        want = [p for p in signature_params(f) if p not in ("self", "cls")]
        got = [p for p in functions[key] if p not in ("self", "cls")]
        if key == "Tolerances.__init__":
            assert got == list(dual_euler.Tolerances.FIELDS)
        else:
            assert got == want, key


def dask_module():
    """`dual_euler.dask`, or the test skipped when dask is absent (only the dask-specific
    checks are skipped: the main package's run regardless)."""
    return pytest.importorskip("dual_euler.dask")


def test_the_dask_stub_covers_everything_public():
    module = dask_module()
    functions, _ = stub("dask.pyi")
    assert set(module.__all__) == set(functions)


@pytest.mark.parametrize("name", ["dual_euler", "dual_euler.dask"])
def test_every_public_function_has_an_example(name):
    module = dual_euler if name == "dual_euler" else dask_module()
    missing = [k for k, f in public(module).items()
               if not k.endswith("__init__") and ">>>" not in (inspect.getdoc(f) or "")]
    assert missing == []
