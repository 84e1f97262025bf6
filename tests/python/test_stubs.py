# SPDX-License-Identifier: MIT
# The type stubs written after the build (python/stubgen.py) are valid Python, name every
# public function and class of the module, and carry the docstrings help() shows.
import ast
import pathlib
import re

import volsig
import volsig._core as core


def test_stubs_parse_and_cover_the_module():
    stub = pathlib.Path(core.__file__).with_name("_core.pyi")
    tree = ast.parse(stub.read_text(encoding="utf-8"))
    defined = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    public = {name for name in vars(core) if not name.startswith("_")}
    assert public <= defined, f"missing from the stubs: {sorted(public - defined)}"
    functions = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    # The histogram's docstring lists the estimators from the registry, as `volsig hist --help`.
    doc = ast.get_docstring(functions["histogram"])
    assert "central" in doc and "knn-wls" in doc, doc
    assert doc == volsig.histogram.__doc__.split("\n", 1)[1].strip()
    # Keyword defaults survive: the stub's are those of the module's own signature line,
    # "histogram(dataset: …, …, bins: object = 512, …, smooth: int = 0, …)".
    args = functions["histogram"].args
    names = [a.arg for a in args.args]
    defaults = dict(zip(names[len(names) - len(args.defaults):], args.defaults))
    signature = volsig.histogram.__doc__.splitlines()[0]
    for keyword in ["bins", "smooth", "k", "second"]:
        m = re.search(rf"\b{keyword}: [^=,]+ = ('[^']*'|[^,)]+)", signature)
        assert m, signature
        assert ast.literal_eval(defaults[keyword]) == ast.literal_eval(m.group(1)), keyword
