// tclvm info FILE [--asf SKELETON]: a summary of a motion-capture file.
//
// Dispatch is on the file's extension through kInfoKinds below: adding a file kind (the
// .tclvm model files) is one entry there and its function.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "covariance/registry.h"
#include "flag_checks.h"
#include "mocap/bvh.h"
#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "model/model_info.h"
#include "motion_input.h"
#include "util/error.h"
#include "util/lists.h"

namespace fs = std::filesystem;
namespace po = boost::program_options;

namespace tclvm::cli {

namespace {

struct InfoRequest {
  fs::path file;
  std::string asf;   // --asf (AMC only)
  double fps = 0;    // --fps (AMC only; 0 = by the folder rule)
};

int bones_with_dofs(const mocap::Skeleton& s) {
  return static_cast<int>(std::count_if(s.bones.begin(), s.bones.end(), [](const mocap::Bone& b) { return !b.dofs.empty(); }));
}

void print_skeleton_summary(const mocap::Skeleton& s) {
  std::printf("  bones: %zu (%d with DOFs)\n", s.bones.size(), bones_with_dofs(s));
  std::printf("  channels: %d (root %s, then every bone's DOFs in :bonedata order)\n", s.channel_count(),
              join(s.root_order, " ").c_str());
}

int info_asf(const InfoRequest& r) {
  const mocap::Skeleton s = mocap::read_asf(r.file);
  std::printf("%s: ASF skeleton '%s'\n", r.file.string().c_str(), s.name.c_str());
  std::printf("  units: length %g, mass %g, angles in %s\n", s.length_unit, s.mass_unit,
              s.angles_in_degrees ? "degrees" : "radians");
  std::printf("  root: order %s, axis %s\n", join(s.root_order, " ").c_str(), s.root_axis.c_str());
  print_skeleton_summary(s);
  std::printf("  %-3s %-10s %-9s %-10s %s\n", "id", "bone", "dofs", "length", "parent");
  for (const auto& b : s.bones)
    std::printf("  %-3d %-10s %-9s %-10g %s\n", b.id, b.name.c_str(), b.dofs.empty() ? "-" : join(b.dofs, " ").c_str(),
                b.length, b.parent < 0 ? "root" : s.bones[b.parent].name.c_str());
  return 0;
}

int info_amc(const InfoRequest& r) {
  const fs::path asf = skeleton_for_amc(r.file, r.asf);
  const mocap::Skeleton s = mocap::read_asf(asf);
  const mocap::Motion m = mocap::read_amc(r.file, s);
  const auto [fps, rule] = amc_frame_rate(r.file, r.fps);
  std::printf("%s: AMC motion read against %s\n", r.file.string().c_str(), asf.string().c_str());
  std::printf("  frames: %ld", m.frame_count());
  if (m.frame_count() > 0) std::printf(" (numbered %ld..%ld)", m.frame_numbers.front(), m.frame_numbers.back());
  std::printf("\n  frame rate: %g fps (%s)\n", fps, rule.c_str());
  std::printf("  duration: %.3f s\n", m.frame_count() > 1 ? double(m.frame_count() - 1) / fps : 0.0);
  print_skeleton_summary(s);
  if (m.frame_count() > 0) {
    // Where the root goes, from the forward kinematics (ASF length units).
    const Eigen::MatrixXd J = mocap::joint_positions(s, m);
    const Eigen::Vector3d a = J.block<1, 3>(0, 0).transpose(), b = J.block<1, 3>(J.rows() - 1, 0).transpose();
    std::printf("  root: from (%.3f, %.3f, %.3f) to (%.3f, %.3f, %.3f), %.3f length units horizontally\n", a.x(),
                a.y(), a.z(), b.x(), b.y(), b.z(), std::hypot(b.x() - a.x(), b.z() - a.z()));
  }
  return 0;
}

int info_bvh(const InfoRequest& r) {
  const mocap::Bvh bvh = mocap::read_bvh(r.file);
  const long end_sites = std::count_if(bvh.joints.begin(), bvh.joints.end(), [](const mocap::BvhJoint& j) { return j.end_site; });
  std::printf("%s: BVH motion, root '%s'\n", r.file.string().c_str(), bvh.joints.empty() ? "" : bvh.joints[0].name.c_str());
  std::printf("  joints: %ld (+%ld End Sites)\n", long(bvh.joints.size()) - end_sites, end_sites);
  std::printf("  channels: %d\n", bvh.channel_count());
  std::printf("  frames: %ld\n", long(bvh.frames.rows()));
  std::printf("  frame time: %g s (%g fps)\n", bvh.frame_time, 1.0 / bvh.frame_time);
  return 0;
}

// The file kinds `info` understands, by extension (lower case).
int info_model(const InfoRequest& r) {
  std::fputs(model::describe_model_file(r.file.string()).c_str(), stdout);
  return 0;
}

struct InfoKind {
  const char* extension;
  const char* what;
  int (*run)(const InfoRequest&);
};
const std::vector<InfoKind> kInfoKinds = {
    {".asf", "ASF skeleton", &info_asf},
    {".amc", "AMC motion (with --asf, or the skeleton its header names)", &info_amc},
    {".bvh", "BVH motion", &info_bvh},
    {".tclvm", "tclvm model (docs/model-format.md)", &info_model},
};

std::string accepted_kinds() {
  std::string s;
  for (const auto& k : kInfoKinds) s += std::string(s.empty() ? "" : ", ") + k.extension + " (" + k.what + ")";
  return s;
}

}  // namespace

int run_info(const Args& args) {
  po::options_description opts("tclvm info FILE [--asf SKELETON]: summary of an ASF, AMC or BVH file");
  InfoRequest r;
  std::string file;
  opts.add_options()("help,h", "this help")
      ("file", po::value(&file), "the file (.asf, .amc, .bvh)")
      ("asf", po::value(&r.asf), "skeleton to read an AMC file against (default: the ASF its header names, next to it or one folder up)")
      ("fps", po::value(&r.fps)->default_value(0), "frame rate of an AMC file (default: R in a folder named Rfps/, e.g. 30fps/, else 120)");
  po::positional_options_description pos;
  pos.add("file", 1);
  const auto vm = parse_options(args, opts, &pos);
  if (vm.count("help")) {
    std::cout << opts << "\naccepted files: " << accepted_kinds() << "\n";
    // A model's kernels are printed by the covariances themselves, so every row of the
    // registry is described without a case here.
    std::cout << "\nkernels a model may use (the registry, covariance/registry.cpp):\n";
    for (const auto& k : covariance::kernel_registry()) std::printf("  %-13s %s\n", k.name.c_str(), k.summary.c_str());
    std::fflush(stdout);
    return 0;
  }
  if (file.empty()) throw Error("no FILE given; accepted files: " + accepted_kinds());
  check_fps_flag(r.fps);
  r.file = file;
  const std::string ext = extension_of(r.file);
  for (const auto& k : kInfoKinds)
    if (ext == k.extension) {
      if (ext != ".amc" && (!r.asf.empty() || r.fps != 0))
        throw Error("--asf and --fps apply to .amc files only, not to " + r.file.string());
      return k.run(r);
    }
  throw Error(r.file.string() + ": unknown file kind '" + ext + "'; accepted: " + accepted_kinds());
}

}  // namespace tclvm::cli
