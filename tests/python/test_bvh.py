"""BVH from Python: tclvm.read_bvh reads any hierarchy, a Bvh gives its channels, nodes,
offsets and world positions as numpy arrays, takes other frames (checked) and writes back
what it read; examples/bvh_motion.py trains on BVH files and writes simulated motion on their
skeleton."""
import os
import subprocess
import sys

import numpy as np
import pytest

import tclvm

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TWO_JOINT = os.path.join(ROOT, "tests", "fixtures", "small", "two_joint.bvh")


@pytest.fixture(scope="module")
def gait_bvh(tmp_path_factory):
    d = tclvm.generated_gait()
    path = str(tmp_path_factory.mktemp("bvh") / "walk.bvh")
    tclvm.write_pose_bvh(path, d["Y"][:d["lengths"][0]])
    return path


def test_a_hand_written_file_reads_as_written():
    b = tclvm.read_bvh(TWO_JOINT)
    assert b.node_names == ["hips", "knee", "knee/End Site"]
    assert b.parents == [-1, 0, 1]
    np.testing.assert_array_equal(b.offsets, [[1, 0, 0], [0, -2, 0], [0, -3, 0]])
    assert b.channel_names == ["hips.Xposition", "hips.Yposition", "hips.Zposition", "hips.Zrotation",
                               "hips.Xrotation", "hips.Yrotation", "knee.Xrotation"]
    np.testing.assert_array_equal(b.frames, [[0, 5, 0, 0, 0, 0, 0], [0, 5, 0, 90, 0, 0, 90]])
    assert b.frame_time == 0.04 and b.channel_count == 7
    assert b.root_steps == [0, 2]  # hips Xposition, Zposition
    assert repr(b) == "tclvm.Bvh(3 nodes, 7 channels, 2 frames at 25 fps)"
    # Frame 0: the rest pose, the hips at OFFSET + position; the knee 2 below, its end 3 more.
    p = b.positions()
    assert p.shape == (2, 9)
    np.testing.assert_allclose(p[0], [1, 5, 0, 1, 3, 0, 1, 0, 0], atol=1e-12)
    # Frame 1: hips turned 90 degrees about z, the knee bent 90 degrees about x.
    np.testing.assert_allclose(p[1, 3:6], [3, 5, 0], atol=1e-12)


def test_written_back_it_reads_the_same(gait_bvh, tmp_path):
    b = tclvm.read_bvh(gait_bvh)
    out = str(tmp_path / "again.bvh")
    b.write(out)
    c = tclvm.read_bvh(out)
    assert c.node_names == b.node_names and c.parents == b.parents and c.channel_names == b.channel_names
    np.testing.assert_array_equal(c.offsets, b.offsets)
    np.testing.assert_array_equal(c.frames, b.frames)  # shortest round-trip decimals: exact
    assert c.frame_time == b.frame_time
    np.testing.assert_array_equal(c.positions(), b.positions())


def test_other_frames_are_checked_and_a_copy_is_independent(gait_bvh):
    b = tclvm.read_bvh(gait_bvh)
    c = b.copy()
    c.frames = np.zeros((5, b.channel_count))
    assert c.frames.shape == (5, b.channel_count) and b.frames.shape[0] > 5
    assert c.positions().shape == (5, 3 * len(b.node_names))
    with pytest.raises(ValueError, match="frames"):
        c.frames = np.zeros((5, b.channel_count - 1))
    bad = np.zeros((2, b.channel_count))
    bad[1, 3] = np.nan
    with pytest.raises(ValueError, match="frames"):
        c.frames = bad
    with pytest.raises(ValueError, match="frame_time"):
        c.frame_time = -1.0
    with pytest.raises(ValueError, match="frame_time"):
        c.frame_time = float("inf")
    c.frame_time = 1 / 60
    assert repr(c).endswith("5 frames at 60 fps)")


def test_a_malformed_file_is_a_parse_error_naming_file_and_line(tmp_path):
    path = tmp_path / "cut.bvh"
    path.write_text(open(TWO_JOINT).read().replace("OFFSET 0 -2 0", "OFFSET 0 -2"))
    with pytest.raises(tclvm.ParseError, match="cut.bvh:9: expected an OFFSET coordinate"):
        tclvm.read_bvh(str(path))
    with pytest.raises(tclvm.Error, match="no such file"):
        tclvm.read_bvh(str(tmp_path / "missing.bvh"))


def run_example(*args):
    r = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "bvh_motion.py"), *map(str, args)],
                       capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=os.path.dirname(tclvm.__path__[0])))
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def test_the_example_trains_on_bvh_files_and_writes_motion_on_their_skeleton(gait_bvh, tmp_path):
    d = tclvm.generated_gait()
    starts = np.concatenate([[0], np.cumsum(d["lengths"])])
    run = str(tmp_path / "run.bvh")
    i = d["activities"].index("run")
    tclvm.write_pose_bvh(run, d["Y"][starts[i]:starts[i + 1]])
    out = run_example("--activity", "walk", gait_bvh, "--activity", "run", run, "--iterations", 30, "--steps", 60,
                      "--out", tmp_path / "out")
    assert "read 2 BVH files: 38 nodes, 96 channels" in out and "(walk 1, run 1)" in out
    assert "trained 30 iterations" in out
    sim = tclvm.read_bvh(str(tmp_path / "out" / "sim_walk.bvh"))
    walk = tclvm.read_bvh(gait_bvh)
    assert sim.channel_names == walk.channel_names and sim.frames.shape == (61, walk.channel_count)
    assert np.isfinite(sim.frames).all()
    # It walks on: the root goes forward about as fast as the training walk does.
    x = walk.channel_names.index(walk.node_names[0] + ".Xposition")
    z = walk.channel_names.index(walk.node_names[0] + ".Zposition")
    speed = lambda b: np.linalg.norm(b.frames[-1, [x, z]] - b.frames[0, [x, z]]) / (b.frames.shape[0] - 1)
    assert 0.5 * speed(walk) < speed(sim) < 2 * speed(walk)
    assert tclvm.Model.load(str(tmp_path / "out" / "bvh_model.tclvm")).activities == ["walk", "run"]


def test_a_model_trained_with_bvh_keeps_the_hierarchy_for_the_command(gait_bvh, tmp_path, tclvm_cli):
    b = tclvm.read_bvh(gait_bvh)
    out = str(tmp_path / "m.tclvm")
    tclvm.train(b.pose(), M=10, iterations=5, dynamics="gp", out=out, bvh=b)
    assert "poses: the channels of a BVH hierarchy of 38 nodes" in tclvm_cli("info", out).stdout
    sim = str(tmp_path / "sim.bvh")
    tclvm_cli("simulate", "--model", out, "--from", "unknown", "--steps", "20", "--bvh", sim)
    assert tclvm.read_bvh(sim).channel_names == b.channel_names
    with pytest.raises(tclvm.Error, match="the BVH hierarchy has 96 channels, the data 95 columns"):
        tclvm.train(b.pose()[:, :95], M=10, iterations=2, bvh=b)
    with pytest.raises(ValueError, match="bvh with resume"):
        tclvm.train(resume=out, iterations=6, bvh=b)


def test_the_example_refuses_files_of_different_hierarchies(gait_bvh, tmp_path):
    r = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "bvh_motion.py"), "--activity", "walk",
                        gait_bvh, TWO_JOINT, "--out", str(tmp_path)], capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=os.path.dirname(tclvm.__path__[0])))
    assert r.returncode != 0 and "has another hierarchy" in r.stderr


def test_pose_is_the_commands_pose_vector_and_with_poses_its_inverse(gait_bvh):
    b = tclvm.read_bvh(gait_bvh)
    pose = b.pose()
    assert pose.shape == (b.frames.shape[0] - 1, b.channel_count)
    root = b.node_names[0]
    x, z, y = (b.channel_names.index(root + "." + a + "position") for a in "XZY")
    np.testing.assert_allclose(pose[:, x], np.diff(b.frames[:, x]), rtol=0, atol=1e-12)  # steps
    np.testing.assert_array_equal(pose[:, y], b.frames[1:, y])  # the height as written
    back = b.with_poses(pose)
    assert back.channel_names == b.channel_names and back.frames.shape == pose.shape
    # The root's steps summed from 0; every rotation the same angle (mod 360) as the file's.
    np.testing.assert_allclose(back.frames[:, x], b.frames[1:, x] - b.frames[0, x], rtol=0, atol=1e-9)
    rot = [i for i, n in enumerate(b.channel_names) if n.endswith("rotation")]
    turn = np.remainder(back.frames[:, rot] - b.frames[1:, rot] + 180, 360) - 180
    np.testing.assert_allclose(turn, 0, atol=1e-9)
    with pytest.raises(ValueError, match="pose"):
        b.with_poses(np.zeros((3, b.channel_count + 1)))
