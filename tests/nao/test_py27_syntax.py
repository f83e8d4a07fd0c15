"""The bridge and the stand-in naoqi module must stay valid Python 2.7 (NAOqi 2.1 on a V5 has
no Python 3, and this machine has no Python 2): walk their syntax trees and refuse every construct
that Python 2.7 does not have."""
import ast
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
FILES = [os.path.join(HERE, "..", "..", "bridge", "safefall_bridge.py"),
         os.path.join(HERE, "naoqi", "__init__.py")]

_PY3_ONLY = tuple(getattr(ast, n) for n in (
    "JoinedStr", "Nonlocal", "AsyncFunctionDef", "AsyncFor", "AsyncWith", "Await", "YieldFrom",
    "AnnAssign", "NamedExpr", "MatMult", "Starred") if hasattr(ast, n))


def python3_only(source):
    """The Python-3-only constructs in `source`, as 'line: what'."""
    found = []
    for node in ast.walk(ast.parse(source)):
        line = getattr(node, "lineno", 0)
        if isinstance(node, _PY3_ONLY):
            if isinstance(node, ast.Starred) and not isinstance(getattr(node, "ctx", None),
                                                                ast.Store):
                continue  # f(*args) is fine in 2.7; `a, *b = x` is not
            found.append("%d: %s" % (line, type(node).__name__))
        if isinstance(node, (ast.FunctionDef, ast.Lambda)):
            a = node.args
            if a.kwonlyargs or getattr(a, "posonlyargs", []):
                found.append("%d: keyword-only/positional-only arguments" % line)
            if any(x.annotation for x in a.args + a.kwonlyargs) or getattr(node, "returns", None):
                found.append("%d: annotations" % line)
        if isinstance(node, ast.Raise) and node.cause is not None:
            found.append("%d: raise ... from" % line)
        if isinstance(node, ast.Dict) and None in node.keys:
            found.append("%d: {**d} in a dict display" % line)
        if isinstance(node, ast.Call) and any(k.arg is None for k in node.keywords) and \
                sum(1 for k in node.keywords if k.arg is None) > 1:
            found.append("%d: several **kwargs in one call" % line)
        if isinstance(node, ast.ClassDef) and node.keywords:
            found.append("%d: class keywords (metaclass=...)" % line)
    if "from __future__ import" not in source or "print_function" not in source:
        found.append("0: missing 'from __future__ import print_function'")
    return found


class Python27Syntax(unittest.TestCase):
    def test_files_use_only_python_2_7_syntax(self):
        for path in FILES:
            if not os.path.exists(path):
                continue
            with open(path) as f:
                self.assertEqual(python3_only(f.read()), [], path)

    def test_the_check_finds_python_3_only_syntax(self):
        src = ("from __future__ import print_function\n"
               "def f(a, *, b: int) -> None:\n    nonlocal a\n    x = f'{a}'\n"
               "    h, *t = a\n    raise E() from None\n")
        found = python3_only(src)
        for what in ("keyword-only", "annotations", "Nonlocal", "JoinedStr", "Starred",
                     "raise ... from"):
            self.assertTrue(any(what in f for f in found), (what, found))


if __name__ == "__main__":
    sys.exit(unittest.main())
