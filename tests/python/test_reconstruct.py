"""Model.reconstruct on NaN-marked arrays against the commands: on Table 1's protocol
(embedded generated gait) it gives exactly the errors the missing_data driver computes for
the same model with each procedure, and on a trial file exactly what `tclvm reconstruct`
writes; present values stay as given."""
import csv
import glob
import os
import subprocess

import numpy as np
import pytest

import tclvm

# Past 100, where a run in segments (tclvm train's default) would restart L-BFGS: the
# published model trains in one run, as the driver does, so the iterates stay the driver's.
ITERATIONS = 110
PROCEDURES = ["authors", "per-frame", "sequence"]


@pytest.fixture(scope="module")
def protocol():
    return tclvm.missing_data_protocol()


@pytest.fixture(scope="module")
def table1_model(protocol):
    # The published Table 1 model (missing-data-protocol.md) by name, as examples/table1.py
    # builds it: the authors' objective has neither hyperpriors nor a latent prior.
    t = protocol.training
    return tclvm.train(t["Y"], lengths=t["lengths"], activities=t["activities"],
                       **tclvm.published_table1(3, 100), iterations=ITERATIONS, seed=1)


@pytest.fixture(scope="module")
def driver_rows(tmp_path_factory, cli_env):
    binary = os.environ.get("TCLVM_BINARY")
    driver = binary and os.path.join(os.path.dirname(os.path.dirname(binary)), "experiments", "missing_data")
    if not driver or not os.path.exists(driver):
        pytest.skip("the missing_data driver is not built beside TCLVM_BINARY")
    out = tmp_path_factory.mktemp("driver")
    r = subprocess.run([driver, "--method", "gplvm", "--latent-dims", "3", "--iterations", str(ITERATIONS),
                        "--reconstruction", ",".join(PROCEDURES), "--seed", "1", "--out", str(out)],
                       capture_output=True, text=True, env=cli_env)
    assert r.returncode == 0, r.stdout + r.stderr
    with open(out / "missing_data.csv") as f:
        return {row["reconstruction"]: row for row in csv.DictReader(f) if row["method"] == "gplvm"}


@pytest.mark.parametrize("procedure", PROCEDURES)
def test_errors_equal_the_missing_data_drivers(protocol, table1_model, driver_rows, procedure):
    row = driver_rows[procedure]
    for name, column in (("leg", "leg_rms_deg"), ("body", "body_rms_deg")):
        filled, X, activity = table1_model.reconstruct(protocol.with_missing(name), procedure=procedure)
        assert X.shape == (protocol.test.shape[0], 3)
        assert activity == ("" if procedure == "per-frame" else row["dynamics"])
        assert protocol.rms_degrees(name, filled) == pytest.approx(float(row[column]), rel=1e-12, abs=0)


# With learned output scales too: both weigh the columns by them (infer::observation_model);
# and from the dynamics' starts, which both take from the same path; and with the dynamics
# chosen by validation.
@pytest.mark.parametrize("scales,starts,choice", [([], False, "evidence"), (["--learn-scales"], False, "evidence"),
                                                  ([], True, "evidence"), ([], True, "validation")],
                         ids=["plain", "learned-scales", "dynamics-starts", "validation"])
def test_a_trial_file_is_filled_in_as_tclvm_reconstruct_does(tclvm_cli, tmp_path, scales, starts, choice):
    gen = tmp_path / "gen"
    tclvm_cli("generate", "--out", gen)
    model = tmp_path / "m.tclvm"
    tclvm_cli("train", "--iterations", "15", "-M", "30", "--dynamics", "gp-fitc", "--dynamics-diff",
              "--dynamics-inducing", "30", *scales, "--out", model)
    asf = glob.glob(str(gen / "*.asf"))[0]
    amc = sorted(glob.glob(str(gen / "**" / "*.amc"), recursive=True))[-1]
    out = tmp_path / "filled.amc"
    r = tclvm_cli("reconstruct", "--model", model, "--asf", asf, "--amc", amc, "--missing", "leg", "--from", "20",
                  "--iterations", "50", *(["--dynamics-starts"] if starts else []), "--dynamics-choice", choice,
                  "--out", out)
    sk = tclvm.read_asf(asf)
    motion = tclvm.read_amc(amc, sk)
    first = motion.frame_numbers.index(20)  # frame index; pose row first - 1
    y = tclvm.pose59(motion.channels)
    leg = tclvm.missing_data_protocol().missing_sets["leg"]
    y[first - 1:, leg] = np.nan
    m = tclvm.Model.load(str(model))
    filled, _, activity = m.reconstruct(y, procedure="authors", iterations=50, dynamics_starts=starts,
                                        dynamics_choice=choice)
    assert ("dynamics: %s " % activity) in r.stdout
    assert ("RMS error of the columns hidden" in r.stdout) == (choice == "validation")
    assert ("starts: the path of inducing points" in r.stdout) == starts
    cli = tclvm.pose59(tclvm.read_amc(str(out), sk).channels)
    np.testing.assert_allclose(filled[first - 1:, leg], cli[first - 1:, leg], rtol=0, atol=1e-10)


def test_present_values_stay_and_missing_ones_are_filled(protocol, table1_model):
    y = protocol.with_missing("leg")
    missing = np.isnan(y)
    assert missing.sum() == len(protocol.missing_sets["leg"]) * (y.shape[0] - protocol.missing_from)
    filled, _, _ = table1_model.reconstruct(np.asfortranarray(y))
    assert np.all(np.isfinite(filled))
    np.testing.assert_array_equal(filled[~missing], y[~missing])
    # Better than nothing: closer to the truth than the training mean.
    truth = protocol.test
    mean_guess = np.broadcast_to(table1_model.bias, truth.shape)
    assert np.abs(filled - truth)[missing].mean() < np.abs(mean_guess - truth)[missing].mean()


def test_reconstruction_options_are_checked(table1_model, protocol):
    y = protocol.with_missing("leg")
    with pytest.raises(tclvm.Error, match=r"procedure 'joint': accepted authors, per-frame, sequence"):
        table1_model.reconstruct(y, procedure="joint")
    with pytest.raises(tclvm.Error, match=r"activity 'jog' is not in the model \(its activities: walk, run\)"):
        table1_model.reconstruct(y, activity="jog")
    with pytest.raises(tclvm.Error, match=r"dynamics_choice 'posterior': accepted evidence, validation"):
        table1_model.reconstruct(y, dynamics_choice="posterior")
    # Every frame lacks a column another frame has: no complete frame to choose the dynamics by.
    y[::2, 0] = np.nan
    y[1::2, 1] = np.nan
    with pytest.raises(tclvm.Error, match=r"0 complete frame\(s\); at least two are needed to tell the activities "
                                          r"apart \(or name the activity: walk, run\)"):
        table1_model.reconstruct(y)
    # A column absent from every frame (a channel the data never had) leaves the frames with
    # every other column complete: they choose the dynamics, and the column is filled in.
    y = protocol.with_missing("leg")
    y[:, 0] = np.nan
    filled, _, activity = table1_model.reconstruct(y, iterations=20)
    assert activity in ("walk", "run") and np.all(np.isfinite(filled[:, 0]))
