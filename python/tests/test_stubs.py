"""The type stubs name every public class, function and attribute."""

import ast

import elastocap
from conftest import REPO

STUB = REPO / "crates" / "elastocap-py" / "python" / "elastocap" / "__init__.pyi"


def stub_names():
    tree = ast.parse(STUB.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            top.add(node.name)
            members[node.name] = {
                n.name if isinstance(n, (ast.FunctionDef,)) else n.target.id
                for n in node.body
                if isinstance(n, ast.FunctionDef) or (isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name))
            }
        elif isinstance(node, ast.FunctionDef):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            top.add(node.target.id)
    return top, members


def test_every_public_name_has_a_stub():
    top, members = stub_names()
    assert set(elastocap.__all__) <= top
    native = [elastocap.Scene, elastocap.Settings, elastocap.Solver, elastocap.Result,
              elastocap.Errors, elastocap.Verification]
    for cls in native:
        public = {n for n in vars(cls) if not n.startswith("_")}
        missing = public - members[cls.__name__]
        assert not missing, f"{cls.__name__}: {missing} not in the stub"


def test_py_typed_ships():
    assert (STUB.parent / "py.typed").exists()
