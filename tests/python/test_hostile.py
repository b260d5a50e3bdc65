"""What a fuzzing pass over the Python module found (25 December 2026), each now an error or
right: two threads on one model (a segfault; wrong values), a refused objective(theta) that
left the bad theta in the model (which then could not be saved and loaded), pickle protocols
0 and 1 (std::terminate), a Model never filled (a segfault), labels that made an unloadable
file, options ignored on resume, out= checked only after training, NUL in paths."""
import pickle
import threading

import numpy as np
import pytest

import tclvm


@pytest.fixture(scope="module")
def model():
    d = tclvm.generated_gait()
    return tclvm.train(d["Y"][:200], q=2, M=10, iterations=3, device="cpu")


def test_threads_on_one_model_take_turns_and_get_the_single_thread_answers(model):
    p0 = model.params.copy()
    f0, g0 = model.objective_gradient()
    X = model.X[:5].copy()
    mean0 = model.predict(X)[0]
    theta = model.params + 0.05
    f_theta = model.objective(theta)
    failures = []

    def gradients():
        for _ in range(15):
            f, g = model.objective_gradient()
            if f != f0 or not np.array_equal(g, g0):
                failures.append("objective_gradient")

    def predictions():
        for _ in range(15):
            if not np.array_equal(model.predict(X)[0], mean0):
                failures.append("predict")

    def shifted():
        for _ in range(15):
            if model.objective(theta) != f_theta:
                failures.append("objective(theta)")

    threads = [threading.Thread(target=t) for t in (gradients, gradients, predictions, shifted)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert failures == []
    assert np.array_equal(model.params, p0)


def test_a_refused_theta_leaves_the_model_as_it_was(model):
    p0 = model.params.copy()
    f0 = model.objective()
    with pytest.raises(tclvm.Error):
        model.objective(np.full(model.num_params, -800.0))
    with pytest.raises(tclvm.Error):
        model.objective_gradient(np.full(model.num_params, 1e308))
    assert np.array_equal(model.params, p0)
    assert model.objective() == f0
    assert tclvm.Model.from_bytes(model.to_bytes()).objective() == f0


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_every_pickle_protocol_gives_back_the_model(model, protocol):
    back = pickle.loads(pickle.dumps(model, protocol=protocol))
    assert np.array_equal(back.params, model.params) and back.objective() == model.objective()


def test_a_model_never_filled_is_an_error_not_a_crash():
    empty = tclvm.Model.__new__(tclvm.Model)
    for use in (lambda: empty.num_params, lambda: repr(empty), lambda: empty.objective(), lambda: empty.to_bytes()):
        with pytest.raises((tclvm.Error, TypeError)):
            use()
    failed = tclvm.Model.__new__(tclvm.Model)
    with pytest.raises(tclvm.Error):
        failed.__setstate__(b"garbage")
    with pytest.raises((tclvm.Error, TypeError)):
        repr(failed)


def test_labels_a_model_file_cannot_keep_and_activities_without_pairs_are_refused(tmp_path):
    Y = tclvm.generated_gait()["Y"][:200]
    for labels, message in ((["wa\nlk", "run"], "without line breaks"), (["", "run"], "must be non-empty")):
        with pytest.raises(tclvm.Error, match=message):
            tclvm.train(Y, lengths=[100, 100], activities=labels, dynamics="gp", M=5, iterations=1,
                        out=str(tmp_path / "x.tclvm"))
    with pytest.raises(tclvm.Error, match="activity 'a' has no sequence of 2 frames or more"):
        tclvm.train(Y, lengths=[1, 199], activities=["a", "b"], dynamics="gp", M=5, iterations=1)
    with pytest.raises(TypeError, match="a list of labels, one per sequence, not a string"):
        tclvm.train(Y, lengths=[100, 100], activities="wr", dynamics="gp", M=5, iterations=1)
    # A numpy array of lengths is a list of lengths.
    m = tclvm.train(Y, lengths=np.array([100, 100]), activities=["walk", "run"], dynamics="gp", M=5, iterations=1)
    assert m.activities == ["walk", "run"]


def test_resume_refuses_options_that_would_change_the_model(tmp_path):
    Y = tclvm.generated_gait()["Y"][:200]
    out = str(tmp_path / "r.tclvm")
    tclvm.train(Y, M=10, q=2, iterations=2, out=out)
    # The library's check, the one tclvm train --resume makes, naming the option as written.
    for options, message in ((dict(M=50), r"M 50 contradicts the model being resumed \(.*r.tclvm has 10\)"),
                             (dict(q=7), r"q 7 contradicts"),
                             (dict(latent_dim=7), r"latent_dim 7 contradicts"),
                             (dict(beta=5.0), r"beta 5 contradicts .* has 1000\)"),
                             (dict(seed=3), r"seed 3 contradicts"),
                             (dict(free_inducing=True), r"free_inducing contradicts .* has tied inducing points"),
                             (dict(learn_scales=True), r"learn_scales contradicts .* has no learned output scales"),
                             (dict(kernel="rbf"), "kernel cannot be given with resume="),
                             (dict(dynamics="gp-fitc"), "dynamics cannot be given with resume=")):
        with pytest.raises(ValueError, match=message):
            tclvm.train(resume=out, iterations=4, **options)
    with pytest.raises(ValueError, match="lengths and activities cannot be given with resume"):
        tclvm.train(resume=out, iterations=4, lengths=[200])
    # Options that agree with the file, and the run's own, go on.
    assert tclvm.train(resume=out, iterations=4, M=10, q=2, beta=1000.0, seed=1,
                       dynamics_fit=0).training["iterations"] == 4


def test_options_given_twice_or_as_booleans_are_refused():
    Y = tclvm.generated_gait()["Y"][:50]
    with pytest.raises(TypeError, match="got option inducing twice"):
        tclvm.train(Y, M=5, inducing=7, iterations=1)
    with pytest.raises(TypeError, match=r"option iterations = True: expected int"):
        tclvm.train(Y, M=5, iterations=True)


def test_out_is_checked_before_training_and_paths_with_nul_are_refused(model, tmp_path):
    Y = tclvm.generated_gait()["Y"][:50]
    with pytest.raises(tclvm.Error, match="out"):
        tclvm.train(Y, M=5, iterations=100000, out=str(tmp_path / "missing" / "x.tclvm"))
    with pytest.raises(tclvm.Error, match="out"):
        tclvm.train(Y, M=5, iterations=100000, out=str(tmp_path))
    for call in (lambda: model.save(str(tmp_path / "a\0b.tclvm")), lambda: tclvm.Model.load(str(tmp_path) + "\0x"),
                 lambda: tclvm.train(Y, M=5, iterations=1, out=str(tmp_path / "a\0b"))):
        with pytest.raises(ValueError, match="embedded null byte"):
            call()
    assert not (tmp_path / "a").exists()


def test_a_test_trial_on_the_generated_gait_is_refused(monkeypatch):
    monkeypatch.delenv("TCLVM_DATA", raising=False)
    with pytest.raises(ValueError, match="test_trial applies to CMU data only"):
        tclvm.missing_data_protocol(test_trial=5)
    assert "generated" in tclvm.missing_data_protocol().source


def test_every_parameter_fixed_and_a_nan_start_are_refused_by_name():
    Y = tclvm.generated_gait()["Y"][:60]
    with pytest.raises(tclvm.Error, match="every parameter of the model is held fixed"):
        tclvm.train(Y, M=5, iterations=2, fix=["*"])
    with pytest.raises(tclvm.Error, match="must be finite"):
        tclvm.pose59_to_channels(np.zeros((3, 59)), (0.0, float("nan"), 0.0))
