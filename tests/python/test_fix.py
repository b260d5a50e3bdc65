"""tclvm.train(fix=[...]) against `tclvm train --fix`: the same names and globs hold the same
parameters fixed (the models are equal, parameter for parameter), a name that matches
nothing and a fix on a resumed model are tclvm.Error with the command's message."""
import numpy as np
import pytest

import tclvm

FLAGS = ["--iterations", "6", "-M", "20", "--dynamics", "gp", "--seed", "2"]
OPTIONS = dict(iterations=6, M=20, dynamics="gp", seed=2)


@pytest.fixture(scope="module")
def gait():
    return tclvm.generated_gait()


def train_both(tclvm_cli, gait, path, fix_flags, fix):
    tclvm_cli("train", *FLAGS, *fix_flags, "--out", path)
    cli = tclvm.Model.load(str(path))
    py = tclvm.train(gait["Y"], lengths=gait["lengths"], activities=gait["activities"], fix=fix, **OPTIONS)
    return cli, py


def test_a_name_and_a_glob_fix_what_the_command_fixes(tclvm_cli, gait, tmp_path):
    cli, py = train_both(tclvm_cli, gait, tmp_path / "fix.tclvm",
                         ["--fix", "mapping.log white.variance", "--fix", "dynamics.walk.*"],
                         ["mapping.log white.variance", "dynamics.walk.*"])
    assert py.fixed_names == cli.fixed_names  # the glob expanded to the names it matched
    assert py.fixed_names[0] == "mapping.log white.variance"
    assert len(py.fixed_names) == 4 and all(n.startswith("dynamics.walk.") for n in py.fixed_names[1:])
    assert py.param_names == cli.param_names
    assert "mapping.log white.variance" not in py.param_names
    assert not [n for n in py.param_names if n.startswith("dynamics.walk.")]
    assert [n for n in py.param_names if n.startswith("dynamics.run.")]  # the other activity still learns
    np.testing.assert_array_equal(py.params, cli.params)
    free = tclvm.train(gait["Y"], lengths=gait["lengths"], activities=gait["activities"], **OPTIONS)
    assert free.fixed_names == []
    assert free.num_params == py.num_params + 4  # white variance and walk's three hyperparameters


def test_a_name_that_matches_nothing_gives_the_commands_message(tclvm_cli, gait, tmp_path):
    r = tclvm_cli("train", *FLAGS, "--fix", "mapping.log whit.variance", "--out", tmp_path / "x.tclvm", check=False)
    assert r.returncode == 1
    message = r.stderr.strip().split("error: ", 1)[1]
    assert "no parameter is named 'mapping.log whit.variance'" in message
    with pytest.raises(tclvm.Error) as e:
        tclvm.train(gait["Y"], lengths=gait["lengths"], activities=gait["activities"],
                    fix=["mapping.log whit.variance"], **OPTIONS)
    assert str(e.value) == message


def test_fix_on_a_resumed_model_and_a_mistyped_fix_are_refused(gait, tmp_path):
    out = tmp_path / "r.tclvm"
    tclvm.train(gait["Y"], lengths=gait["lengths"], activities=gait["activities"], out=str(out), **OPTIONS)
    with pytest.raises(tclvm.Error, match=r"--fix cannot change what a resumed model holds fixed"):
        tclvm.train(resume=str(out), iterations=8, fix=["mapping.log beta"])
    with pytest.raises(TypeError, match=r"option fix = 3: expected list"):
        tclvm.train(gait["Y"], fix=3)
