#!/usr/bin/env python3
"""Finds a Python interpreter that has the modules tclvm's scripts need (numpy, matplotlib).

The `python3` first on PATH is often not Debian's (pyenv, conda, a venv) and may lack the
packages `scripts/deps.sh` installs for /usr/bin/python3. Every script of the project
starts with

    import numpy_python; numpy_python.require("numpy", "matplotlib")

which returns at once where the modules import, and otherwise re-runs the script, same
arguments, under the first interpreter that has them: $TCLVM_PYTHON, each python3 on PATH,
then /usr/bin/python3. Without one it exits with a message naming the modules and the
interpreters tried, never a traceback.

Command line (the C++ drivers and tests use it, so there is one way to find Python):

    python3 tools/numpy_python.py numpy matplotlib   # prints the interpreter, exit 1 if none
"""
import os
import shutil
import subprocess
import sys

_GUARD = "TCLVM_PYTHON_REEXEC"  # set on re-exec, so a bad candidate cannot loop


def _imports(modules):
    try:
        for m in modules:
            __import__(m)
        return True
    except ImportError:
        return False


def _candidates():
    seen = set()
    named = [os.environ.get("TCLVM_PYTHON", "")]
    named += [os.path.join(d, "python3") for d in os.environ.get("PATH", "").split(os.pathsep) if d]
    named.append("/usr/bin/python3")
    for c in named:
        path = shutil.which(c) if c else None
        real = os.path.realpath(path) if path else None
        if real and real not in seen:
            seen.add(real)
            yield path


def find(modules):
    """The first candidate interpreter in which every module imports, or None."""
    probe = "import " + ", ".join(modules)
    for py in _candidates():
        try:
            ok = subprocess.run([py, "-c", probe], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                timeout=60).returncode == 0
        except (OSError, subprocess.TimeoutExpired):
            ok = False
        if ok:
            return py
    return None


def _missing_message(modules):
    tried = ", ".join(_candidates()) or "none"
    return (f"{os.path.basename(sys.argv[0])}: needs Python with {', '.join(modules)}; "
            f"none of these interpreters has them: {tried}. On Debian: apt-get install "
            f"python3-numpy python3-matplotlib (then /usr/bin/python3 has them), or set TCLVM_PYTHON.")


def require(*modules):
    """Returns when `modules` import here; else re-runs this script under an interpreter
    that has them, or exits with status 1 and a message."""
    if _imports(modules):
        return
    py = None if os.environ.get(_GUARD) else find(modules)
    if py is None:
        sys.exit(_missing_message(modules))
    os.environ[_GUARD] = "1"
    os.execv(py, [py] + sys.argv)


def main(argv):
    modules = argv[1:] or ["numpy", "matplotlib"]
    if any(a.startswith("-") for a in modules):
        print(__doc__.strip())
        return 0 if argv[1:] in (["-h"], ["--help"]) else 2
    py = find(modules)
    if py is None:
        print(_missing_message(modules), file=sys.stderr)
        return 1
    print(py)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
