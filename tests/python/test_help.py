# SPDX-License-Identifier: MIT
# help() in Python says what the CLI's --help says: each option both offer is described by
# the same sentence. The two texts are compared as the user reads them (the CLI's output
# and the docstrings), so an edit on either side alone fails here.
import os
import re
import subprocess

import pytest

import volsig

# (CLI subcommand, CLI flag, Python function, keyword)
SHARED = [
    ("hist", "--x", volsig.histogram, "x"),
    ("hist", "--y", volsig.histogram, "y"),
    ("hist", "--z", volsig.histogram, "z"),
    ("hist", "--gradient", volsig.histogram, "gradient"),
    ("hist", "--d2", volsig.histogram, "second"),
    ("hist", "--k", volsig.histogram, "k"),
    ("hist", "--neighbourhood", volsig.histogram, "neighbourhood"),
    ("hist", "--smooth", volsig.histogram, "smooth"),
    ("hist", "--outlier", volsig.histogram, "outlier"),
    ("hist", "--all-steps", volsig.histogram, "all_steps"),
    ("derive", "--gradient", volsig.derive, "gradient"),
    ("derive", "--k", volsig.derive, "k"),
    ("smooth", "--levels", volsig.smooth, "levels"),
    ("render", "--azimuth", volsig.render, "azimuth"),
    ("render", "--elevation", volsig.render, "elevation"),
    ("render", "--zoom", volsig.render, "zoom"),
    ("render", "--orthographic", volsig.render, "orthographic"),
    ("render", "--step", volsig.render, "step_length"),
    ("render", "--time", volsig.render, "time"),
    ("info", "--array", volsig.read, "array"),
    ("info", "--q", volsig.read, "q_file"),
]

# What the CLI adds after the shared sentence: its own syntax or a pointer to a command.
CLI_TAILS = re.compile(r"\s*(\(volsig methods\)|\(default: [^)]*\)|, e\.g\. \S+|\(a:b, pLO:pHI or auto\))\s*$")


def flag_entry(help_text, flag):
    """(default, description) as CLI11 prints them: "  --k UINT=32   Mesh …", the
    description on the next line when the flag's column is full."""
    lines = help_text.splitlines()
    for i, line in enumerate(lines):
        m = re.match(rf"\s+(?:-\w,)?{re.escape(flag)}(\s.*)?$", line)
        if not m:
            continue
        rest = m.group(1) or ""
        parts = re.split(r"\s{2,}", rest.strip(), maxsplit=1)
        kind = parts[0] if parts and not rest.startswith("  ") else ""
        description = parts[1] if len(parts) > 1 else (parts[0] if rest.startswith("  ") else "")
        if not description:
            description = lines[i + 1].strip()
        default = kind.split("=", 1)[1].split()[0] if "=" in kind else None
        return default, description
    raise AssertionError(f"{flag} is not in the help:\n{help_text}")


def flag_help(help_text, flag):
    text = flag_entry(help_text, flag)[1]
    while True:
        stripped = CLI_TAILS.sub("", text)
        if stripped == text:
            return text.strip()
        text = stripped


@pytest.fixture(scope="module")
def cli_help():
    exe = os.environ.get("VOLSIG_CLI")
    if not exe or not os.path.exists(exe):
        pytest.skip("VOLSIG_CLI does not name the built volsig command")
    cache = {}

    def get(command):
        if command not in cache:
            cache[command] = subprocess.run([exe, command, "--help"], check=True, capture_output=True,
                                            text=True).stdout
        return cache[command]

    return get


@pytest.mark.parametrize("command,flag,function,keyword", SHARED, ids=[f"{c} {f}" for c, f, _, _ in SHARED])
def test_python_and_the_cli_describe_an_option_alike(cli_help, command, flag, function, keyword):
    sentence = flag_help(cli_help(command), flag)
    doc = " ".join(function.__doc__.split())
    assert f"{keyword}: {sentence}" in doc, f"the CLI says {sentence!r} for {flag}; help({function.__name__}) says:\n{doc}"


# The shared options whose defaults both show (the rest default to "automatic" or off).
SHOWN_DEFAULTS = {("hist", "--d2"), ("hist", "--k"), ("hist", "--neighbourhood"), ("hist", "--x"), ("hist", "--y"),
                  ("render", "--azimuth"), ("render", "--elevation"), ("render", "--zoom"), ("render", "--step")}
DEFAULTS = [entry for entry in SHARED if entry[:2] in SHOWN_DEFAULTS]


def cli_default(help_text, flag):
    default = flag_entry(help_text, flag)[0]
    assert default is not None, f"{flag} shows no default:\n{help_text}"
    return default


def python_default(function, keyword):
    """The default in pybind11's signature line: "name(…, k: int = 32, …)"."""
    m = re.search(rf"\b{keyword}: [^=,]+ = ('[^']*'|[^,)]+)", function.__doc__.splitlines()[0])
    assert m, f"{keyword} has no default in {function.__doc__.splitlines()[0]}"
    return m.group(1).strip("'")


@pytest.mark.parametrize("command,flag,function,keyword", DEFAULTS, ids=[f"{c} {f}" for c, f, _, _ in DEFAULTS])
def test_python_and_the_cli_start_from_the_same_defaults(cli_help, command, flag, function, keyword):
    cli, py = cli_default(cli_help(command), flag), python_default(function, keyword)
    try:
        assert float(cli) == float(py)
    except ValueError:
        assert cli == py


def test_the_bins_default_is_the_clis(cli_help):
    per_axis = {int(b) for b in cli_default(cli_help("hist"), "--bins").split("x")}
    assert per_axis == {int(python_default(volsig.histogram, "bins"))}
