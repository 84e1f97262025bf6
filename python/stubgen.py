# SPDX-License-Identifier: MIT
"""Writes the type stubs of volsig._core from the built module itself.

pybind11 puts each function's signature (with its defaults) on the first line of its
docstring and the description after it; the stubs repeat both, so an editor's hints and
help() say the same as the code. Usage: stubgen.py OUT.pyi (with the module importable).
"""
import inspect
import os
import re
import sys
import tempfile

# This script's folder holds the package's sources, without the built extension: the
# built package on PYTHONPATH must be the one imported.
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != HERE]

import volsig._core as core  # noqa: E402

TYPES = {
    "volsig._core.": "",
    "numpy.ndarray[numpy.float32]": "numpy.ndarray",
    "numpy.ndarray[numpy.float64]": "numpy.ndarray",
    "numpy.ndarray[numpy.uint64]": "numpy.ndarray",
    "numpy.ndarray[numpy.uint32]": "numpy.ndarray",
    "numpy.ndarray[numpy.uint8]": "numpy.ndarray",
    "List[": "list[",
    "Tuple[": "tuple[",
    "Dict[": "dict[",
}


def tidy(text):
    for a, b in TYPES.items():
        text = text.replace(a, b)
    # Defaults pybind11 prints as reprs of C++ objects are shown as "...".
    text = re.sub(r"(\w+)\[(\d+)\]", r"\1", text)  # list[float[3]]: a fixed size, not a type
    return re.sub(r"= <[^>]*>", "= ...", text)


def split_doc(doc, name):
    """The signature lines (one per overload) and the description."""
    lines = (doc or "").strip().splitlines()
    sigs = [l for l in lines if l.startswith(name + "(")]
    rest = [l for l in lines if not l.startswith(name + "(")]
    while rest and not rest[0].strip():
        rest.pop(0)
    return sigs, "\n".join(rest).strip()


def docstring(text, indent):
    if not text:
        return ""
    body = text.replace('"""', "'''")
    return f'{indent}    """{body}"""\n'


def function(name, obj, indent="", method=False):
    sigs, text = split_doc(obj.__doc__, name)
    out = ""
    for sig in sigs or [f"{name}(*args, **kwargs) -> object"]:
        sig = tidy(sig)
        if method:  # pybind11 writes "self: volsig._core.X"; stubs write "self"
            sig = re.sub(r"^(\w+)\(self: [^,)]*", r"\1(self", sig)
        if len(sigs) > 1:
            out += f"{indent}@overload\n"
        out += f"{indent}def {sig}:\n{docstring(text, indent)}{indent}    ...\n"
    return out


def klass(name, cls):
    out = f"class {name}:\n"
    if cls.__doc__:
        out += docstring(cls.__doc__.strip(), "")
    for attr, value in sorted(vars(cls).items()):
        if attr.startswith("__") and attr not in ("__init__", "__repr__"):
            continue
        if attr == "__init__" and "Initialize self" in (getattr(value, "__doc__", "") or ""):
            continue  # no constructor of its own: made by its static methods
        if isinstance(value, property):
            # The return type from the getter's signature "(self: …) -> T"; the
            # description is the property's own docstring.
            m = re.search(r"->\s*(.+)$", (value.fget.__doc__ or "").strip().split("\n")[0])
            ret = tidy(m.group(1)) if m else "object"
            text = (value.__doc__ or "").strip()
            if text.startswith("("):  # pybind11 may lead with the getter's signature
                text = text.partition("\n")[2].strip()
            out += f"    @property\n    def {attr}(self) -> {ret}:\n{docstring(text.strip(), '    ')}        ...\n"
        elif isinstance(value, staticmethod) or type(value).__name__ == "builtin_function_or_method":
            fn = getattr(cls, attr)
            out += "    @staticmethod\n" + function(attr, fn, "    ")
        elif callable(value):
            out += function(attr, value, "    ", method=True)
    return out + "\n"


def main(path):
    out = ['"""Type stubs of volsig._core, written by python/stubgen.py from the module."""',
           "from typing import Optional, overload", "import numpy", "", ""]
    body = ""
    for name, obj in sorted(vars(core).items()):
        if name.startswith("_"):
            continue
        if inspect.isclass(obj) and issubclass(obj, BaseException):
            body += f"class {name}(ValueError):\n{docstring(obj.__doc__ or '', '')}    file: str\n    field: str\n    detail: str\n\n"
        elif inspect.isclass(obj):
            body += klass(name, obj)
        elif callable(obj):
            body += function(name, obj) + "\n"
    text = "\n".join(out) + body
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(path)), suffix=".pyi.tmp")
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


if __name__ == "__main__":
    main(sys.argv[1])
