"""Runs one pytest file for ctest: exit 77 (ctest: skipped) with the reason when this
interpreter lacks pytest or numpy, pytest's own status otherwise."""
import importlib.util
import sys

missing = [m for m in ("pytest", "numpy") if importlib.util.find_spec(m) is None]
if missing:
    print("skipped: %s lacks %s (Debian: apt-get install python3-pytest python3-numpy)"
          % (sys.executable, " and ".join(missing)))
    sys.exit(77)
import pytest  # noqa: E402

sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", *sys.argv[1:]]))
