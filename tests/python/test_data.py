"""The data path from Python against the command: ASF/AMC files that `tclvm generate`
writes read back to the embedded gait's pose vectors exactly; the inverse maps them back;
BVH from Python is byte for byte `tclvm export`'s; a simulation and its BVH are `tclvm
simulate`'s."""
import glob
import os

import numpy as np
import pytest

import tclvm


@pytest.fixture(scope="module")
def generated(tclvm_cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("gen") / "gen"
    tclvm_cli("generate", "--out", out)
    return out


@pytest.fixture(scope="module")
def first_trial(generated):
    gait = tclvm.generated_gait()
    name = gait["names"][0]
    amc = glob.glob(os.path.join(str(generated), "**", name + ".amc"), recursive=True)
    assert len(amc) == 1, amc
    asf = glob.glob(os.path.join(str(generated), "*.asf"))
    assert len(asf) == 1, asf
    return gait, asf[0], amc[0]


def test_files_read_back_to_the_embedded_pose_vectors(first_trial):
    gait, asf, amc = first_trial
    sk = tclvm.read_asf(asf)
    tclvm.check_pose59_layout(sk)
    assert sk.channel_count == 62 and len(sk.channel_names) == 62
    motion = tclvm.read_amc(amc, sk)
    Y = tclvm.pose59(motion.channels)
    n = gait["lengths"][0]
    assert Y.shape == (n, 59) == (motion.channels.shape[0] - 1, 59)
    np.testing.assert_array_equal(Y, gait["Y"][:n])
    assert len(tclvm.pose59_column_names()) == 59


def test_the_inverse_maps_back_to_the_same_pose_vectors(first_trial):
    _, asf, amc = first_trial
    channels = tclvm.read_amc(amc, tclvm.read_asf(asf)).channels
    Y = tclvm.pose59(channels)
    back = tclvm.pose59_to_channels(Y, tclvm.pose59_start(channels))
    assert back.shape == (Y.shape[0], 62)
    again = tclvm.pose59(np.vstack([channels[:1], back]))
    np.testing.assert_allclose(again, Y, rtol=0, atol=1e-9)
    # Root translation comes back by integration.
    np.testing.assert_allclose(back[:, [0, 2]], channels[1:, [0, 2]], rtol=0, atol=1e-8)


def test_amc_written_from_python_reads_back_exactly(first_trial, tmp_path):
    _, asf, amc = first_trial
    sk = tclvm.read_asf(asf)
    channels = tclvm.read_amc(amc, sk).channels
    tclvm.write_amc(str(tmp_path / "copy.amc"), np.asfortranarray(channels), sk)
    np.testing.assert_array_equal(tclvm.read_amc(str(tmp_path / "copy.amc"), sk).channels, channels)


def test_bvh_export_is_the_commands(tclvm_cli, first_trial, tmp_path):
    _, asf, amc = first_trial
    cli = tmp_path / "cli.bvh"
    tclvm_cli("export", "--asf", asf, "--amc", amc, "--bvh", cli, "--fps", "30", "--scale", "0.056444")
    py = tmp_path / "py.bvh"
    sk = tclvm.read_asf(asf)
    nodes, channels, frames = tclvm.write_bvh(str(py), sk, tclvm.read_amc(amc, sk).channels, fps=30, scale=0.056444)
    assert py.read_bytes() == cli.read_bytes()
    assert channels == 96 and frames > 0


def test_simulation_is_the_commands(tclvm_cli, tmp_path):
    model = tmp_path / "dyn.tclvm"
    tclvm_cli("train", "--iterations", "10", "-M", "20", "--dynamics", "gp", "--out", model)
    m = tclvm.Model.load(str(model))
    assert m.activities == ["walk", "run"]
    cli_bvh, cli_csv = tmp_path / "cli.bvh", tmp_path / "cli.csv"
    tclvm_cli("simulate", "--model", model, "--from", "run", "--to", "walk", "--steps", "30",
              "--transition-start", "5", "--transition-length", "10", "--bvh", cli_bvh, "--csv", cli_csv)
    s = m.simulate("run", to="walk", steps=30, transition_start=5, transition_length=10)
    assert s["activities"] == ["walk", "run"] and s["X"].shape == (31, 3) and s["poses"].shape == (31, 59)
    table = np.genfromtxt(str(cli_csv), delimiter=",", names=True)
    np.testing.assert_allclose(np.column_stack([table["x0"], table["x1"], table["x2"]]), s["X"], rtol=1e-9, atol=1e-12)
    py_bvh = tmp_path / "py.bvh"
    assert tclvm.write_pose_bvh(str(py_bvh), s["poses"], fps=30) == 31
    assert py_bvh.read_bytes() == cli_bvh.read_bytes()
    with pytest.raises(tclvm.Error, match="activity 'jog' is not in the model"):
        m.simulate("jog")
    # 10^7 steps ran the CLI out of memory: the library refuses past 10^6, for every caller.
    for steps in (0, 10**9):
        with pytest.raises(tclvm.Error, match=f"simulation: {steps} steps, need 1 to 1000000"):
            m.simulate("run", steps=steps)
