# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""The stubs say what the functions take, and help() shows the tools' tables."""

import ast
import inspect
import os
import pydoc
import re

import pytest

import mipkit
import mipkit.distributed
from conftest import run_tool

STUBS = os.path.dirname(mipkit.__file__)


def stub_signatures(name):
    tree = ast.parse(open(os.path.join(STUBS, name)).read())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            a = node.args
            defaults = [ast.literal_eval(d) if d is not None else inspect.Parameter.empty for d in a.kw_defaults]
            positional = [x.arg for x in a.args]
            out[node.name] = (positional, dict(zip([x.arg for x in a.kwonlyargs], defaults)))
    return out


@pytest.mark.parametrize("stub,module", [("__init__.pyi", mipkit), ("distributed.pyi", mipkit.distributed)])
def test_stubs_match_the_functions(stub, module):
    stubs = stub_signatures(stub)
    assert stubs, stub
    for name, (positional, keywords) in stubs.items():
        sig = inspect.signature(getattr(module, name))
        params = sig.parameters.values()
        assert [p.name for p in params if p.kind == p.POSITIONAL_OR_KEYWORD] == positional, name
        assert {p.name: p.default for p in params if p.kind == p.KEYWORD_ONLY} == keywords, name
    public = {n for n in module.__all__ if callable(getattr(module, n)) and not isinstance(getattr(module, n), type)}
    assert public == set(stubs)
    assert os.path.exists(os.path.join(STUBS, "py.typed"))


def test_help_lists_the_filters_and_wraps_of_mkmip_help():
    _, text, _ = run_tool("mkmip", "--help")
    filters = re.findall(r"^\s+([a-z0-9-]+) \(radius [0-9.]+\)", text, re.M)
    wraps = re.search(r"recorded in the file: ([a-z, ]+) \(default clamp\)", text).group(1)
    assert len(filters) >= 9
    doc = pydoc.render_doc(mipkit.make_texture, renderer=pydoc.plaintext)
    for f in filters:
        assert re.search(rf"^\s+{re.escape(f)} \(radius", doc, re.M), f
    assert wraps in doc
    for fn in (mipkit.make_textures, mipkit.resample, mipkit.pyramid):
        assert all(f in fn.__doc__ for f in filters) and wraps in fn.__doc__, fn.__name__
    assert mipkit.memory.__doc__ and mipkit.distributed.make_textures.__doc__


def stub_literals():
    tree = ast.parse(open(os.path.join(STUBS, "__init__.pyi")).read())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Subscript) and \
                getattr(node.value.value, "id", "") == "Literal":
            out[node.targets[0].id] = set(ast.literal_eval(node.value.slice))
    return out


def test_keywords_come_from_mkmips_option_table():
    _, help_text, _ = run_tool("mkmip", "--help")
    literals = stub_literals()
    stub_types = {a.arg: a.annotation for node in ast.parse(open(os.path.join(STUBS, "__init__.pyi")).read()).body
                  if isinstance(node, ast.FunctionDef) and node.name == "make_texture" for a in node.args.kwonlyargs}
    doc = mipkit.make_texture.__doc__
    for fn in (mipkit.make_texture, mipkit.make_textures, mipkit.distributed.make_textures):
        params = inspect.signature(fn).parameters
        for o in mipkit._OPTIONS:
            assert params[o["name"]].default == o["default"], (fn.__name__, o["name"])
    for o in mipkit._OPTIONS:
        assert re.search(rf"^\s+(-\w,)?(--[\w-]+,)*{o['flag']}\b", help_text, re.M), o["flag"]
        assert re.search(rf"^{o['name']}: ", doc, re.M), o["name"]
        if o["choices"]:
            # The stub's Literal (Filter, Wrap, ...) names exactly the table's choices.
            annotation = ast.unparse(stub_types[o["name"]])
            name = re.sub(r"Optional\[(\w+)\]", r"\1", annotation)
            assert literals[name] == set(o["choices"]), o["name"]
    with pytest.raises(TypeError, match="did you mean 'filter'"):
        mipkit.make_texture("in.png", "out.tx", filtr="box")


@pytest.mark.parametrize("fn,rows,tool", [(mipkit.resample, mipkit._RESIZE_OPTIONS, "resample"),
                                          (mipkit.pyramid, mipkit._PYRAMID_OPTIONS, "mkmip")])
def test_resample_and_pyramid_keywords_come_from_the_tables(fn, rows, tool):
    _, help_text, _ = run_tool(tool, "--help")
    params = inspect.signature(fn).parameters
    assert rows
    for o in rows:
        assert params[o["name"]].default == o["default"], o["name"]
        assert re.search(rf"^\s+(-\w,)?(--[\w-]+,)*{o['flag']}\b", help_text, re.M), o["flag"]
        assert re.search(rf"^{o['name']}: ", fn.__doc__, re.M), o["name"]
    assert params["filter"].default == ("lanczos3" if tool == "resample" else "box")


def test_version_is_the_tools():
    _, text, _ = run_tool("mkmip", "--version")
    assert text.strip().endswith(mipkit.__version__)
