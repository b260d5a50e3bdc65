"""Shared fixtures: the built `tclvm` command (TCLVM_BINARY, set by ctest), a scratch
folder, and an environment in which the command uses the embedded generated gait (as
tclvm.generated_gait() does) on the CPU backend, whatever the caller's TCLVM_DATA."""
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli_env():
    env = dict(os.environ)
    env.pop("TCLVM_DATA", None)
    env["TCLVM_DEVICE"] = "cpu"
    return env


@pytest.fixture(scope="session")
def tclvm_cli(cli_env):
    binary = os.environ.get("TCLVM_BINARY")
    if not binary or not os.path.exists(binary):
        pytest.skip("TCLVM_BINARY does not name the built tclvm command (ctest sets it)")

    def run(*args, check=True):
        r = subprocess.run([binary, *map(str, args)], capture_output=True, text=True, env=cli_env)
        if check and r.returncode != 0:
            raise AssertionError("tclvm %s failed (%d):\n%s%s" % (" ".join(map(str, args)), r.returncode, r.stdout, r.stderr))
        return r
    return run


@pytest.fixture(scope="session", autouse=True)
def cpu_device():
    # Python-side models on the CPU backend too, so that both sides compute alike.
    os.environ["TCLVM_DEVICE"] = "cpu"
    os.environ.pop("TCLVM_DATA", None)
