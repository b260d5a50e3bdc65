// The data path for Python: ASF/AMC reading (and AMC writing), the 59-dim pose vector and
// its inverse, BVH export, and the data sets the commands train on (the embedded generated
// gait, CMU subject 35, the Table 1 missing-data protocol).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.h"
#include "bindings.h"
#include "common/metrics.h"
#include "data/cmu35.h"
#include "data/data_source.h"
#include "data/generated.h"
#include "data/missing_data_protocol.h"
#include "data/simulated_motion.h"
#include "mocap/bvh.h"
#include "mocap/motion.h"
#include "mocap/pose59.h"
#include "mocap/skeleton.h"
#include "util/error.h"

namespace tclvm::python {

namespace {
// Trials concatenated as train() takes them: Y (rows of every trial), lengths, activities.
py::dict sequences_dict(const data::Dataset& d) {
  const data::Sequences s = d.concatenate();
  const std::vector<Eigen::Index> lengths = s.lengths();
  py::dict out;
  out["Y"] = to_numpy(Eigen::MatrixXd(s.Y));
  out["lengths"] = lengths;
  out["activities"] = s.activities;
  out["names"] = s.names;
  return out;
}

// The CMU-35 folder given, else $TCLVM_DATA, else none (the embedded generated gait).
std::optional<std::filesystem::path> cmu_dir(const std::string& data) {
  return data::resolve_cmu35_dir(data.empty() ? std::nullopt : std::optional<std::string>(data));
}

mocap::Motion motion_of(const py::array& channels, const mocap::Skeleton& sk, double fps) {
  mocap::Motion m;
  m.channels = matrix_view(channels, "channels", sk.channel_count());
  m.frames_per_second = fps;
  for (long t = 1; t <= m.channels.rows(); ++t) m.frame_numbers.push_back(t);
  return m;
}
}  // namespace

void bind_data(py::module_& mod) {
  py::class_<mocap::Skeleton>(mod, "Skeleton", "An Acclaim skeleton (ASF).")
      .def_readonly("name", &mocap::Skeleton::name)
      .def_readonly("source", &mocap::Skeleton::source)
      .def_property_readonly("channel_names", &mocap::Skeleton::channel_names)
      .def_property_readonly("channel_count", &mocap::Skeleton::channel_count)
      .def_property_readonly("bone_names", [](const mocap::Skeleton& s) {
        std::vector<std::string> n;
        for (const auto& b : s.bones) n.push_back(b.name);
        return n;
      })
      .def("__repr__", [](const mocap::Skeleton& s) {
        return "tclvm.Skeleton('" + s.name + "', " + std::to_string(s.bones.size()) + " bones, " +
               std::to_string(s.channel_count()) + " channels)";
      });
  py::class_<mocap::Motion>(mod, "Motion", "Frames of a skeleton's channels (AMC).")
      .def_property_readonly("channels", [](py::object self) { return readonly_view(self.cast<mocap::Motion&>().channels, self); },
                             "T x C channels (degrees, ASF length units), a read-only view")
      .def_readonly("frame_numbers", &mocap::Motion::frame_numbers)
      .def_readonly("frames_per_second", &mocap::Motion::frames_per_second)
      .def_readonly("source", &mocap::Motion::source)
      .def("__repr__", [](const mocap::Motion& m) {
        return "tclvm.Motion(" + std::to_string(m.frame_count()) + " frames x " + std::to_string(m.channels.cols()) +
               " channels at " + std::to_string(m.frames_per_second) + " fps)";
      });

  mod.def("read_asf", &mocap::read_asf, py::arg("path"), "Reads an ASF skeleton (tclvm.ParseError names file:line).");
  mod.def("read_amc", [](const std::filesystem::path& path, const mocap::Skeleton& sk) { return mocap::read_amc(path, sk); },
          py::arg("path"), py::arg("skeleton"),
          "Reads an AMC motion against its skeleton (frames at 120 fps unless set; CMU's 30fps/ files: 30).");
  mod.def(
      "write_amc",
      [](const std::filesystem::path& path, const py::array& channels, const mocap::Skeleton& sk) {
        mocap::write_amc(path, motion_of(channels, sk, 120), sk);
      },
      py::arg("path"), py::arg("channels"), py::arg("skeleton"),
      "Writes T x C channels as an AMC file (frames numbered from 1) that reads back exactly.");
  mod.def("pose59_column_names", &mocap::pose59_column_names);
  mod.def("check_pose59_layout", &mocap::check_pose59_layout, py::arg("skeleton"),
          "tclvm.Error naming the first channel that differs from the CMU subject-35 layout.");
  mod.def(
      "pose59",
      [](const py::array& channels) {
        return to_numpy(mocap::channels_to_pose59(matrix_view(channels, "channels", mocap::kCmuChannels, 2)));
      },
      py::arg("channels"),
      "T x 62 CMU channels (degrees) -> (T-1) x 59 pose vectors (the missing-data protocol's representation).");
  mod.def(
      "pose59_start",
      [](const py::array& channels) {
        const auto s = mocap::pose59_start(matrix_view(channels, "channels", mocap::kCmuChannels, 1));
        return py::make_tuple(s.tx, s.tz, s.ry_degrees);
      },
      py::arg("channels"), "(tx, tz, ry in degrees) of row 0: what pose59 drops and pose59_to_channels needs.");
  mod.def(
      "pose59_to_channels",
      [](const py::array& pose, const std::optional<std::tuple<double, double, double>>& start) {
        mocap::Pose59Start s;
        if (start) std::tie(s.tx, s.tz, s.ry_degrees) = *start;
        return to_numpy(mocap::pose59_to_channels(matrix_view(pose, "pose", mocap::kPose59Dim), s));
      },
      py::arg("pose"), py::arg("start") = py::none(),
      "The inverse of pose59: N x 59 -> N x 62 channels in degrees, the root integrated from `start` "
      "(tx, tz, ry_degrees; default 0, 0, 0).");
  mod.def(
      "write_bvh",
      [](const std::filesystem::path& path, const mocap::Skeleton& sk, const py::array& channels, double fps,
         double scale) {
        const mocap::Bvh b = mocap::motion_to_bvh(sk, motion_of(channels, sk, fps), scale);
        mocap::write_bvh(path, b);
        return py::make_tuple(b.joints.size(), b.channel_count(), b.frames.rows());
      },
      py::arg("path"), py::arg("skeleton"), py::arg("channels"), py::kw_only(), py::arg("fps") = 30.0,
      py::arg("scale") = 1.0,
      "Exports T x C channels of `skeleton` as BVH (scale 0.056444: CMU units to metres). Returns (nodes, "
      "channels, frames).");
  mod.def(
      "write_pose_bvh",
      [](const std::filesystem::path& path, const py::array& poses, double fps) {
        const mocap::Bvh b = data::bvh_from_poses(matrix_view(poses, "poses", mocap::kPose59Dim), {}, fps);
        mocap::write_bvh(path, b);
        return b.frames.rows();
      },
      py::arg("path"), py::arg("poses"), py::kw_only(), py::arg("fps") = 30.0,
      "Exports N x 59 pose vectors (e.g. Model.simulate's poses) as BVH on the CMU-35 topology skeleton, the root "
      "integrated from the origin (what `tclvm simulate --bvh` writes). Returns the frame count.");

  mod.def("generated_gait", [] { return sequences_dict(data::dataset_from_gait(synth::generate_gait())); },
          "The embedded default data (lib/synth), as `tclvm train` without --data sees it: a dict of Y (raw "
          "59-dim rows of every trial), lengths, activities, names.");
  mod.def(
      "cmu35_training",
      [](const std::string& data) {
        const auto dir = cmu_dir(data);
        if (!dir) throw Error("cmu35_training: no CMU data (give the folder, or set TCLVM_DATA)");
        return sequences_dict(data::load_cmu35(*dir, data::cmu35_training_trials()));
      },
      py::arg("data") = "",
      "CMU subject 35's 31 training trials as `tclvm train --data DIR` reads them (dict as generated_gait); DIR "
      "holds 35.asf and 30fps/, or a cmu35/ folder that does (default $TCLVM_DATA).");

  py::class_<data::MissingDataProtocol>(mod, "MissingDataProtocol",
                                        "Table 1's experiment (docs/missing-data-protocol.md).")
      .def_readonly("source", &data::MissingDataProtocol::source)
      .def_property_readonly("training", [](const data::MissingDataProtocol& p) { return sequences_dict(p.training); },
                             "dict of Y (raw), lengths, activities, names")
      .def_property_readonly("test", [](const data::MissingDataProtocol& p) { return to_numpy(Eigen::MatrixXd(p.test.Y)); },
                             "the test trial's raw 59-dim rows")
      .def_property_readonly("test_name", [](const data::MissingDataProtocol& p) { return p.test.name; })
      .def_property_readonly("test_activity", [](const data::MissingDataProtocol& p) { return p.test.activity; })
      .def_readonly("missing_from", &data::MissingDataProtocol::missing_from, "0-based first row with removed values")
      .def_property_readonly("missing_sets", [](const data::MissingDataProtocol& p) {
        py::dict d;
        for (const auto& s : p.missing_sets) d[py::str(s.name)] = s.columns;
        return d;
      }, "name -> 0-based columns removed (leg, body)")
      .def(
          "with_missing",
          [](const data::MissingDataProtocol& p, const std::string& set) {
            for (const auto& s : p.missing_sets)
              if (s.name == set) {
                Eigen::MatrixXd y = p.test.Y;
                for (int c : s.columns) y.col(c).tail(p.missing_rows()).setConstant(std::nan(""));
                return to_numpy(std::move(y));
              }
            throw Error("missing set '" + set + "' (accepted: leg, body)");
          },
          py::arg("set"), "The test trial with the set's values removed (NaN) from missing_from on.")
      .def(
          "rms_degrees",
          [](const data::MissingDataProtocol& p, const std::string& set, const py::array& reconstructed) {
            const Eigen::MatrixXd y = matrix_view(reconstructed, "reconstructed", mocap::kPose59Dim, p.test.Y.rows());
            for (const auto& s : p.missing_sets)
              if (s.name == set) {
                Eigen::MatrixXd pred(p.missing_rows(), static_cast<Index>(s.columns.size()));
                for (Index j = 0; j < pred.cols(); ++j) pred.col(j) = y.col(s.columns[j]).tail(p.missing_rows());
                return experiments::missing_rms_degrees(p, s, pred);
              }
            throw Error("missing set '" + set + "' (accepted: leg, body)");
          },
          py::arg("set"), py::arg("reconstructed"),
          "The protocol's error of a reconstructed test trial (raw units, all rows): RMS in degrees over the "
          "removed values, normalised with the training statistics.");
  mod.def(
      "missing_data_protocol",
      [](const std::string& data, std::optional<int> test_trial) {
        if (const auto dir = cmu_dir(data)) {
          data::MissingDataOptions o;
          o.test_trial = test_trial.value_or(29);
          return data::cmu35_missing_data(*dir, o);
        }
        // As missing_data --test-sequence: on the generated gait it was ignored silently.
        if (test_trial)
          throw py::value_error("missing_data_protocol: test_trial applies to CMU data only (the generated gait holds "
                                "out its last walk); pass data=DIR");
        return data::generated_missing_data();
      },
      py::arg("data") = "", py::arg("test_trial") = py::none(),
      "Table 1's protocol on CMU subject 35 (data: the folder, or $TCLVM_DATA; test trial 35_NN) or, without "
      "either, on the embedded generated gait.");
}

}  // namespace tclvm::python
