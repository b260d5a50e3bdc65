"""Bad input from Python: arrays of the wrong dtype, shape or with non-finite values, and
bad options, give errors that say what and where; library errors keep the library's
message (the one `tclvm` prints)."""
import numpy as np
import pytest

import tclvm


@pytest.fixture(scope="module")
def model():
    d = tclvm.generated_gait()
    return tclvm.train(d["Y"], iterations=3, M=10)


@pytest.fixture(scope="module")
def Y():
    return tclvm.generated_gait()["Y"]


def test_wrong_dtype_is_a_type_error_naming_it(Y):
    with pytest.raises(TypeError, match=r"Y: dtype int64, expected float64"):
        tclvm.train(Y.astype(np.int64), iterations=1)
    with pytest.raises(TypeError, match=r"Y: dtype float32, expected float64"):
        tclvm.train(Y.astype(np.float32), iterations=1)


def test_wrong_shape_is_a_value_error_naming_it(Y, model):
    with pytest.raises(ValueError, match=r"Y: shape \(%d,\), expected a 2-D array" % Y.shape[0]):
        tclvm.train(Y[:, 0], iterations=1)
    with pytest.raises(ValueError, match=r"Y: shape \(1, 59\), expected at least 2 row"):
        tclvm.train(Y[:1], iterations=1)
    with pytest.raises(ValueError, match=r"X: shape \(4, 2\), expected 3 columns"):
        model.predict(np.zeros((4, 2)))
    with pytest.raises(ValueError, match=r"Y: shape \(4, 58\), expected 59 columns"):
        model.reconstruct(np.zeros((4, 58)))
    with pytest.raises(ValueError, match=r"theta: shape \(3,\), expected \(%d,\)" % model.num_params):
        model.objective(np.zeros(3))


def test_non_finite_values_are_named_by_position(Y, model):
    bad = Y.copy()
    bad[7, 12] = np.nan
    with pytest.raises(ValueError, match=r"Y\[7, 12\] is nan: the values must be finite"):
        tclvm.train(bad, iterations=1)
    bad[7, 12] = np.inf
    with pytest.raises(ValueError, match=r"Y\[7, 12\] is inf"):
        tclvm.train(bad, iterations=1)
    with pytest.raises(ValueError, match=r"Y\[0, 3\] is -inf: only NaN \(a missing value\)"):
        y = Y[:5].copy()
        y[0, 3] = -np.inf
        model.reconstruct(y)
    theta = model.params
    theta[2] = np.nan
    with pytest.raises(ValueError, match=r"theta\[2\] is nan"):
        model.objective(theta)


def test_sequences_must_cover_the_data(Y):
    with pytest.raises(ValueError, match=r"lengths add up to 10 rows, Y has %d" % Y.shape[0]):
        tclvm.train(Y, lengths=[4, 6], iterations=1)
    with pytest.raises(ValueError, match=r"1 activity labels for 2 sequences"):
        tclvm.train(Y, lengths=[10, Y.shape[0] - 10], activities=["walk"], dynamics="gp", iterations=1)


def test_unknown_and_mistyped_options(Y):
    with pytest.raises(TypeError, match=r"unknown option 'latent' \(accepted: .*latent_dim"):
        tclvm.train(Y, latent=2)
    with pytest.raises(TypeError, match=r"option q = '3': expected int"):
        tclvm.train(Y, q="3")
    with pytest.raises(ValueError, match=r"checkpoint_every = 5 needs out="):
        tclvm.train(Y, iterations=1, checkpoint_every=5)
    with pytest.raises(ValueError, match=r"either Y .* or resume"):
        tclvm.train(Y, resume="x.tclvm")


@pytest.mark.parametrize("flags,options", [
    (["--approx", "exact"], dict(approx="exact")),
    (["--dynamics", "lds"], dict(dynamics="lds")),
    (["--back-constraint", "mlp"], dict(back_constraint="mlp")),
    (["--dynamics-diff"], dict(dynamics_diff=True)),
    (["--kernel", "sum(rbf,matern)"], dict(kernel="sum(rbf,matern)")),
    (["--latent-dim", "0"], dict(q=0)),
    (["--device", "opencl:9:9"], dict(device="opencl:9:9")),
    (["--restart-every", "40", "--checkpoint-every", "100"], dict(restart_every=40, checkpoint_every=100)),
    (["--restart-every", "-2"], dict(restart_every=-2)),
    (["--optimiser", "lbfgsb"], dict(optimiser="lbfgsb")),
    (["--fix", "mapping.nonsense"], dict(fix=["mapping.nonsense"])),
])
def test_bad_options_give_the_commands_message(tclvm_cli, Y, tmp_path, flags, options):
    r = tclvm_cli("train", *flags, "--out", tmp_path / "x.tclvm", check=False)
    assert r.returncode == 1
    message = r.stderr.strip().split("error: ", 1)[1]
    with pytest.raises(tclvm.Error) as e:
        tclvm.train(Y, iterations=1, **options)
    assert str(e.value) == message


def test_file_errors_keep_the_library_message(tclvm_cli, tmp_path):
    missing = tmp_path / "none.tclvm"
    r = tclvm_cli("info", missing, check=False)
    with pytest.raises(tclvm.Error) as e:
        tclvm.Model.load(str(missing))
    assert str(e.value) in r.stderr
    broken = tmp_path / "broken.tclvm"
    broken.write_bytes(b"tclvm model\x00 truncated")
    with pytest.raises(tclvm.Error):
        tclvm.Model.load(str(broken))


def test_parse_errors_name_file_and_line():
    import os
    fixtures = os.path.join(os.environ.get("TCLVM_SOURCE_DIR", "."), "tests", "fixtures")
    sk = tclvm.read_asf(os.path.join(fixtures, "small", "tiny.asf"))
    with pytest.raises(tclvm.ParseError, match=r"truncated_frame.amc:\d+: "):
        tclvm.read_amc(os.path.join(fixtures, "bad", "truncated_frame.amc"), sk)
    assert issubclass(tclvm.ParseError, tclvm.Error) and issubclass(tclvm.NumericalError, tclvm.Error)
