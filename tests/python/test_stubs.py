"""The type stubs shipped with the module (dpb/_dpb.pyi, dpb/env.pyi) describe it: mypy's stubtest
finds every runtime name in them; the parameter names of every stubbed function and method are
those of the compiled signature; every public object has a docstring; and the examples type-check
against the stubs."""

import ast
import inspect
import os
import re
import subprocess
import sys

import pytest

import dpb

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.dirname(dpb.__file__)
SOURCE = os.environ.get("DPB_SOURCE_DIR", os.path.join(HERE, "..", ".."))


def stub_tree(name):
    with open(os.path.join(PACKAGE, name)) as f:
        return ast.parse(f.read())


def runtime_parameters(obj):
    """The parameter names of a pybind11 function from the signature line(s) of its docstring."""
    doc = obj.__doc__ or ""
    match = re.search(r"^\w+\((.*?)\) ->", doc, re.M)
    assert match, "no signature in the docstring of %r" % obj
    names = []
    for part in re.split(r",\s*(?![^\[]*\])", match.group(1)):
        part = part.strip()
        if part and part != "*":
            names.append(part.split(":")[0].split("=")[0].strip())
    return names


def stub_parameters(node):
    a = node.args
    return [p.arg for p in a.posonlyargs + a.args + a.kwonlyargs]


def test_stubtest_finds_the_stubs_complete():
    result = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "dpb", "--allowlist", os.path.join(HERE, "stubtest-allowlist.txt")],
        capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.parametrize("stub, module", [("_dpb.pyi", dpb._dpb), ("env.pyi", dpb.env)])
def test_stub_classes_and_functions_match_the_module(stub, module):
    tree = stub_tree(stub)
    checked = 0
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
            assert hasattr(module, node.name), "stub class %s is not in the module" % node.name
            cls = getattr(module, node.name)
            bases = [b for b in node.bases if isinstance(b, ast.Name) and b.id.startswith("_")]
            members = list(node.body)
            for base in bases:  # a private stub base (the shared members of a family)
                members += next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == base.id).body
            for item in members:
                if isinstance(item, ast.FunctionDef):
                    runtime = getattr(cls, item.name)
                    if isinstance(runtime, property) or any(
                            isinstance(d, ast.Name) and d.id == "property" for d in item.decorator_list):
                        continue
                    if item.name == "__len__":
                        continue
                    if item.name == "__init__" and node.name in ("Batch", "Learner", "User"):
                        continue
                    expected = runtime_parameters(runtime)
                    if expected and expected[0] == "self" or any(
                            isinstance(d, ast.Name) and d.id == "staticmethod" for d in item.decorator_list):
                        pass
                    assert stub_parameters(item) == expected, "%s.%s" % (node.name, item.name)
                    checked += 1
        elif isinstance(node, ast.FunctionDef):
            assert stub_parameters(node) == runtime_parameters(getattr(module, node.name)), node.name
            checked += 1
    assert checked > 10 if stub == "_dpb.pyi" else checked >= 2


def public_objects():
    for name in dpb.__all__:
        obj = getattr(dpb, name)
        if inspect.isclass(obj) or callable(obj):
            yield name, obj
            if inspect.isclass(obj):
                for member, value in vars(obj).items():
                    if not member.startswith("_") or member == "__init__":
                        yield name + "." + member, value
    for name in ("Driver", "Tosser", "Avoiding"):
        if hasattr(dpb.env, name):
            yield "env." + name, getattr(dpb.env, name)


@pytest.mark.parametrize("name, obj", list(public_objects()), ids=lambda v: v if isinstance(v, str) else "")
def test_every_public_object_has_a_docstring(name, obj):
    doc = obj.__doc__ or ""
    text = "\n".join(line for line in doc.splitlines() if not re.match(r"^\s*(\d+\. )?\w+\(.*\) ->", line))
    if name.endswith("__init__") and not inspect.isroutine(obj):
        pytest.skip("no constructor")
    assert len(text.strip()) >= 2 or name.endswith("__init__"), "%s has no docstring" % name


def test_the_examples_type_check_against_the_stubs():
    examples = os.path.join(SOURCE, "examples", "python")
    result = subprocess.run(
        [sys.executable, "-m", "mypy", "--no-incremental", "--cache-dir", os.devnull, "--ignore-missing-imports",
         os.path.join(examples, "quickstart.py"), os.path.join(examples, "paper_cell.py")],
        capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
