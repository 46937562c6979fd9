"""The type stubs (csrbf/_csrbf.pyi) describe the module as built: the same
names, the same parameters in the same order, keyword-only where the module
says so, with the same defaults; and every public name is documented."""

import ast
from pathlib import Path

import pytest

import csrbf
import csrbf._csrbf as ext

STUB = Path(ext.__file__).with_name("_csrbf.pyi")


def stub_tree() -> ast.Module:
    return ast.parse(STUB.read_text())


def signature_of(args: ast.arguments) -> list:
    """[(name, keyword_only, default source or None)] without self."""
    positional = args.posonlyargs + args.args
    defaults = [None] * (len(positional) - len(args.defaults)) + list(args.defaults)
    out = [(a.arg, False, None if d is None else ast.unparse(d)) for a, d in zip(positional, defaults)]
    out += [(a.arg, True, None if d is None else ast.unparse(d)) for a, d in zip(args.kwonlyargs, args.kw_defaults)]
    return [entry for entry in out if entry[0] != "self"]


def runtime_signature(function) -> list:
    """The same from pybind11's docstring signature line, e.g.
    'mesh(self: csrbf._csrbf.Decoded, resolution: int = 128, *, ...) -> tuple'."""
    first = function.__doc__.splitlines()[0]
    head = first[:first.rindex(") -> ")] + ")"
    name = head[:head.index("(")]
    # Annotations are pybind11's spellings; only names, order and defaults matter.
    tree = ast.parse(f"def {name}{head[len(name):]}: pass")
    return signature_of(tree.body[0].args)


def stub_functions(body) -> dict:
    """name -> the first (or only) definition's signature; overloads share names and
    differ only in the Literal default of their last keyword."""
    out = {}
    for node in body:
        if isinstance(node, ast.FunctionDef) and not any(
                isinstance(d, ast.Name) and d.id == "property" for d in node.decorator_list):
            out.setdefault(node.name, signature_of(node.args))
    return out


def without_literal_defaults(signature: list) -> list:
    """Overloads spell `report=False` as `report: Literal[False] = False` and
    `report: Literal[True]` (no default): compare names and kinds only there."""
    return [(name, kw, None if default in (None, "False") else default) for name, kw, default in signature]


def test_module_functions_match_the_stubs():
    stubs = stub_functions(stub_tree().body)
    public = {n for n in dir(ext) if not n.startswith("_") and callable(getattr(ext, n))
              and not isinstance(getattr(ext, n), type)}
    assert public == set(stubs)
    for name in public:
        runtime = runtime_signature(getattr(ext, name))
        assert without_literal_defaults(runtime) == without_literal_defaults(stubs[name]), name


@pytest.mark.parametrize("cls", [ext.Decoded, ext.EncodeReport, ext.PointCloud], ids=lambda c: c.__name__)
def test_classes_match_the_stubs(cls):
    node = next(n for n in stub_tree().body if isinstance(n, ast.ClassDef) and n.name == cls.__name__)
    properties = {n.name for n in node.body if isinstance(n, ast.FunctionDef) and any(
        isinstance(d, ast.Name) and d.id == "property" for d in n.decorator_list)}
    methods = stub_functions(node.body)
    runtime_properties = {n for n, v in vars(cls).items() if isinstance(v, property)}
    runtime_methods = {n for n, v in vars(cls).items() if callable(v) and not n.startswith("_")}
    assert properties == runtime_properties
    assert set(methods) - {"__len__"} == runtime_methods
    for name in runtime_methods:
        runtime = runtime_signature(getattr(cls, name))
        assert without_literal_defaults(runtime) == without_literal_defaults(methods[name]), name


def test_every_public_name_is_documented():
    for name in csrbf.__all__:
        obj = getattr(csrbf, name)
        if callable(obj):
            assert obj.__doc__ and len(obj.__doc__) > 10, name
    for cls in (ext.Decoded, ext.EncodeReport, ext.PointCloud):
        for name, value in vars(cls).items():
            if not name.startswith("_"):
                assert value.__doc__, f"{cls.__name__}.{name}"


def test_package_ships_its_stubs():
    package = Path(csrbf.__file__).parent
    assert (package / "py.typed").exists() and STUB.exists()
    assert set(csrbf.__all__) <= set(dir(csrbf))
