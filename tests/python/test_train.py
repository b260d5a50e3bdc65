"""tclvm.train against `tclvm train`: the same options on the same data give the same
model; the objective and gradient from Python are the library's; Fortran order, C order
and strided views of the data train identically."""
import numpy as np
import pytest

import tclvm

# The Table 1 model's structure, small enough for a test: MLP back-constraint, FITC GPDM
# per activity on differences, checkpoints every 10 iterations (segments).
CLI_FLAGS = ["--iterations", "20", "-M", "25", "--dynamics", "gp-fitc", "--dynamics-diff",
             "--dynamics-inducing", "20", "--back-constraint", "mlp:10", "--checkpoint-every", "10",
             "--seed", "3"]
OPTIONS = dict(iterations=20, M=25, dynamics="gp-fitc", dynamics_diff=True, dynamics_inducing=20,
               back_constraint="mlp:10", checkpoint_every=10, seed=3)


@pytest.fixture(scope="module")
def gait():
    return tclvm.generated_gait()


@pytest.fixture(scope="module")
def cli_model(tclvm_cli, tmp_path_factory):
    path = tmp_path_factory.mktemp("cli") / "cli.tclvm"
    tclvm_cli("train", *CLI_FLAGS, "--out", path)
    return tclvm.Model.load(str(path))


@pytest.fixture(scope="module")
def py_model(gait, tmp_path_factory):
    out = tmp_path_factory.mktemp("py") / "py.tclvm"
    seen = []
    m = tclvm.train(gait["Y"], lengths=gait["lengths"], activities=gait["activities"], out=str(out),
                    progress=lambda p: seen.append((p.iteration, p.objective)), **OPTIONS)
    return m, out, seen


def test_python_model_equals_cli_model(cli_model, py_model):
    m = py_model[0]
    assert m.training["iterations"] == cli_model.training["iterations"] == 20
    assert m.param_names == cli_model.param_names
    np.testing.assert_array_equal(m.params, cli_model.params)
    np.testing.assert_array_equal(m.X, cli_model.X)
    assert m.training["objective"] == cli_model.training["objective"]
    assert m.terms == cli_model.terms == ["mapping", "x_prior", "dynamics"]
    assert m.activities == cli_model.activities


def test_python_objective_equals_the_library_objective(cli_model):
    # The C++ training recorded the objective at its best point, which the file holds.
    f = cli_model.objective()
    assert abs(f - cli_model.training["objective"]) <= 1e-12 * abs(f)
    f2, g = cli_model.objective_gradient(cli_model.params)
    assert f2 == f and g.shape == (cli_model.num_params,) and np.all(np.isfinite(g))


def test_gradient_matches_finite_differences(cli_model):
    theta = cli_model.params.copy()
    f, g = cli_model.objective_gradient(theta)
    rng = np.random.default_rng(0)
    for i in rng.choice(theta.size, 12, replace=False):
        h = 1e-6 * max(1.0, abs(theta[i]))
        tp, tm = theta.copy(), theta.copy()
        tp[i] += h
        tm[i] -= h
        fd = (cli_model.objective(tp) - cli_model.objective(tm)) / (2 * h)
        assert abs(fd - g[i]) <= 1e-4 * max(1.0, abs(g[i])), (cli_model.param_names[i], fd, g[i])
    # Evaluating elsewhere leaves the model's parameters as they were.
    np.testing.assert_array_equal(cli_model.params, theta)


def test_progress_callback_sees_every_iteration(py_model):
    m, _, seen = py_model
    assert [i for i, _ in seen] == list(range(1, 21))
    # The recorded objective is the best one seen, less what the dynamics fit after the run
    # gained (only the dynamics' hyperparameters move there, with X held).
    assert m.training["dynamics_fit"] > 0
    assert m.training["objective"] < min(f for _, f in seen)
    assert m.summary.iterations == 20 and m.summary.termination == "MAXEVAL_REACHED"


def test_saved_file_is_the_trained_model(py_model):
    m, out, _ = py_model
    again = tclvm.Model.load(str(out))
    np.testing.assert_array_equal(again.params, m.params)


def test_memory_layout_does_not_change_the_model(gait):
    opts = dict(iterations=5, M=10)
    Y = gait["Y"]
    ref = tclvm.train(np.ascontiguousarray(Y), **opts)
    fortran = tclvm.train(np.asfortranarray(Y), **opts)
    wide = np.zeros((Y.shape[0], 2 * Y.shape[1]))
    wide[:, ::2] = Y
    strided = tclvm.train(wide[:, ::2], **opts)
    for m in (fortran, strided):
        np.testing.assert_array_equal(m.params, ref.params)


def test_resume_continues_to_the_uninterrupted_run(gait, tmp_path):
    first = tmp_path / "first.tclvm"
    opts = dict(M=10, checkpoint_every=5)
    full = tclvm.train(gait["Y"], iterations=10, out=str(tmp_path / "full.tclvm"), **opts)
    tclvm.train(gait["Y"], iterations=5, out=str(first), **opts)
    resumed = tclvm.train(resume=str(first), iterations=10, out=str(first), **opts)
    assert resumed.training["iterations"] == 10
    np.testing.assert_array_equal(resumed.params, full.params)


def test_views_are_read_only_and_results_owned(py_model):
    m = py_model[0]
    X = m.X
    assert not X.flags.writeable
    assert np.shares_memory(X, m.X)  # the model's own memory, not a copy
    mean, var = m.predict(X[:4])
    assert mean.flags.writeable and mean.shape == (4, 59) and var.shape == (4,)


def test_published_table1_is_the_drivers_configuration():
    # The model these options build is the missing_data driver's byte for byte (C++
    # test_train_config; test_reconstruct here trains it); the run's options stay the caller's.
    assert tclvm.published_table1(4, 200) == dict(
        latent_dim=4, inducing=200, free_inducing=False, inducing_placement="spaced", approx="fitc", kernel="sum(rbf,bias,white)",
        init="pca", beta=1e3, no_hyperprior=True, no_latent_prior=True, learn_scales=False, dynamics="gp-fitc",
        dynamics_diff=True, dynamics_inducing=200, fixed_dynamics=False, back_constraint="mlp:10",
        restart_every=0,  # one L-BFGS run, as the driver trains
        dynamics_fit=500)  # and the dynamics' hyperparameters fitted after it, as the driver does


def test_fix_holds_parameters_out_and_unknown_names_are_refused(gait):
    kw = dict(iterations=5, M=20)
    free = tclvm.train(gait["Y"], **kw)
    held = tclvm.train(gait["Y"], fix=["mapping.log beta"], **kw)  # as tclvm train --fix
    assert held.fixed_names == ["mapping.log beta"] and free.fixed_names == []
    assert "mapping.log beta" not in held.param_names  # the optimiser's vector leaves it out
    assert held.param_names == [n for n in free.param_names if n != "mapping.log beta"]
    with pytest.raises(tclvm.Error, match="mapping.nonsense"):
        tclvm.train(gait["Y"], fix=["mapping.nonsense"], **kw)
    with pytest.raises(TypeError, match="fix"):
        tclvm.train(gait["Y"], fix="mapping.log beta", **kw)


def test_learn_scales_is_the_cli_flag(gait, tclvm_cli, tmp_path):
    # learn_scales=True trains the model `tclvm train --learn-scales` trains: one log scale
    # per column among the parameters, the same iterates.
    kw = dict(iterations=8, M=20, seed=1)
    m = tclvm.train(gait["Y"], learn_scales=True, **kw)
    D = gait["Y"].shape[1]
    assert [n for n in m.param_names if n.startswith("mapping.log scale[")] == \
        ["mapping.log scale[%d]" % j for j in range(D)]
    path = tmp_path / "cli.tclvm"
    tclvm_cli("train", "--learn-scales", "--iterations", "8", "-M", "20", "--seed", "1", "--out", path)
    cli = tclvm.Model.load(str(path))
    assert np.array_equal(cli.params, m.params)
    s = m.output_scales
    assert s.shape == (D,) and abs(np.log(s).sum()) < 1e-9 and s.max() / s.min() > 1.5
    plain = tclvm.train(gait["Y"], **kw)
    assert "mapping.log scale[0]" not in plain.param_names
    assert np.array_equal(plain.output_scales, np.ones(D))


def test_inducing_placement_is_the_cli_flag(gait, tclvm_cli, tmp_path):
    # inducing_placement="per-activity" trains the model `tclvm train --inducing-placement
    # per-activity` trains (the same iterates), another model than the spaced frames'.
    kw = dict(iterations=6, M=20, seed=1, dynamics="gp-fitc", dynamics_inducing=20)
    lengths, activities = gait["lengths"], gait["activities"]
    m = tclvm.train(gait["Y"], lengths=lengths, activities=activities, inducing_placement="per-activity", **kw)
    path = tmp_path / "cli.tclvm"
    tclvm_cli("train", "--inducing-placement", "per-activity", "--iterations", "6", "-M", "20", "--seed", "1",
              "--dynamics", "gp-fitc", "--dynamics-inducing", "20", "--out", path)
    assert np.array_equal(tclvm.Model.load(str(path)).params, m.params)
    plain = tclvm.train(gait["Y"], lengths=lengths, activities=activities, **kw)
    assert not np.array_equal(plain.params, m.params)
    with pytest.raises(tclvm.Error, match=r"--inducing-placement 'kmeans': accepted spaced, per-activity"):
        tclvm.train(gait["Y"], inducing_placement="kmeans", **kw)
    # Without activity labels there is nothing to split by.
    with pytest.raises(tclvm.Error, match=r"per-activity needs the frames' activity labels, at least two .* 'unknown'"):
        tclvm.train(gait["Y"], inducing_placement="per-activity", iterations=2, M=20)
