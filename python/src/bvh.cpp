// BVH for Python (mocap/bvh.h): read any BVH file, its hierarchy and channels as numpy arrays,
// its joints' world positions (forward kinematics), and write it back with other frames — so
// that motion in the format most capture libraries and tools hand out can be trained on
// (tclvm.train takes any N x D array) and simulated motion goes back out on its own skeleton.
#include <cmath>
#include <cstdio>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.h"
#include "bindings.h"
#include "mocap/bvh.h"
#include "mocap/bvh_pose.h"
#include "util/error.h"

namespace tclvm::python {

namespace {
void set_frames(mocap::Bvh& b, const py::array& frames) {
  b.frames = matrix_view(frames, "frames", b.channel_count(), 0);
}

void set_frame_time(mocap::Bvh& b, double seconds) {
  if (!(seconds > 0) || !std::isfinite(seconds))
    throw py::value_error("Bvh.frame_time: " + std::to_string(seconds) + " s, must be > 0 and finite");
  b.frame_time = seconds;
}
}  // namespace

void bind_bvh(py::module_& mod) {
  py::class_<mocap::Bvh>(mod, "Bvh",
                         "A BVH motion: its hierarchy (nodes in file order, End Sites named '<parent>/End Site'), "
                         "frame time and frames (T x channels, in the MOTION section's units and order: positions "
                         "as written, rotations in degrees).")
      .def_property("frames", [](const mocap::Bvh& b) { return to_numpy(Eigen::MatrixXd(b.frames)); }, &set_frames,
                    "T x channel_count array (a copy); assign an array with channel_count columns to replace them")
      .def_property("frame_time", [](const mocap::Bvh& b) { return b.frame_time; }, &set_frame_time,
                    "seconds per frame")
      .def_property_readonly("channel_count", &mocap::Bvh::channel_count)
      .def_property_readonly("channel_names", &mocap::Bvh::channel_names, "'<joint>.<channel>', e.g. 'Hips.Zrotation', in column order")
      .def_property_readonly("root_steps", &mocap::bvh_root_steps,
                             "the columns of the ROOT's Xposition and Zposition, which pose() turns into steps")
      .def_property_readonly("node_names", [](const mocap::Bvh& b) {
        std::vector<std::string> n;
        for (const auto& j : b.joints) n.push_back(j.name);
        return n;
      })
      .def_property_readonly("parents", [](const mocap::Bvh& b) {
        std::vector<int> p;
        for (const auto& j : b.joints) p.push_back(j.parent);
        return p;
      }, "each node's parent index, -1 for the ROOT")
      .def_property_readonly("offsets", [](const mocap::Bvh& b) {
        Eigen::MatrixXd o(static_cast<Index>(b.joints.size()), 3);
        for (std::size_t i = 0; i < b.joints.size(); ++i) o.row(static_cast<Index>(i)) = b.joints[i].offset.transpose();
        return to_numpy(std::move(o));
      }, "nodes x 3: each node's OFFSET from its parent")
      .def(
          "positions",
          [](const mocap::Bvh& b) {
            Eigen::MatrixXd p;
            {
              py::gil_scoped_release nogil;
              p = mocap::bvh_positions(b);
            }
            return to_numpy(std::move(p));
          },
          "World positions of every node at every frame (forward kinematics): T x (3 nodes), x y z per node.")
      .def(
          "write",
          [](const mocap::Bvh& b, const std::filesystem::path& path) {
            py::gil_scoped_release nogil;
            mocap::write_bvh(path, b);
          },
          py::arg("path"), "Writes the file atomically (the hierarchy as read, the frames as they are now).")
      .def(
          "pose",
          [](const mocap::Bvh& b) { return to_numpy(mocap::bvh_to_pose(b, "Bvh.pose")); },
          "The (T-1) x channels pose vectors `tclvm train --data *.bvh` trains on (mocap/bvh_pose.h): the channels "
          "as written, rotations unwrapped, the root's Xposition and Zposition as steps, the first frame dropped.")
      .def(
          "with_poses",
          [](const mocap::Bvh& b, const py::array& pose) {
            mocap::Bvh out = b;
            out.frames = mocap::bvh_frames_from_pose(b, matrix_view(pose, "pose", b.channel_count(), 0));
            return out;
          },
          py::arg("pose"),
          "A copy of this hierarchy whose frames are the inverse of pose() (e.g. Model.simulate's poses of a model "
          "trained on pose()): the root's steps summed from 0.")
      .def("copy", [](const mocap::Bvh& b) { return b; }, "An independent copy (e.g. to give it other frames).")
      .def("__repr__", [](const mocap::Bvh& b) {
        char fps[32];
        std::snprintf(fps, sizeof fps, "%.6g", 1 / b.frame_time);
        return "tclvm.Bvh(" + std::to_string(b.joints.size()) + " nodes, " + std::to_string(b.channel_count()) +
               " channels, " + std::to_string(b.frames.rows()) + " frames at " + fps + " fps)";
      });
  mod.def(
      "read_bvh",
      [](const std::filesystem::path& path) {
        py::gil_scoped_release nogil;
        return mocap::read_bvh(path);
      },
      py::arg("path"), "Reads a BVH file (any hierarchy); tclvm.ParseError naming file and line on bad input.");
}

}  // namespace tclvm::python
