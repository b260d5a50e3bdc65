"""What every example starts with: an interpreter that has numpy (tools/numpy_python.py
re-runs the script under one), then tclvm, installed (pip install .) or from the build tree
(build/python).

    from example_setup import ROOT, import_tclvm
    tclvm = import_tclvm("table1.py")
"""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def import_tclvm(script):
    """numpy made importable (or the script re-run where it is), then tclvm imported; a
    message naming the script and what to do when tclvm is not built."""
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import numpy_python

    numpy_python.require("numpy")
    try:
        import tclvm  # pip install . (or PYTHONPATH=build/python)
    except ImportError:
        sys.path.insert(0, os.path.join(ROOT, "build", "python"))  # the build tree's module
        try:
            import tclvm
        except ImportError as e:
            sys.exit(f"{script}: cannot import tclvm ({e}); build it (bash scripts/build.sh) or pip install .")
    return tclvm
