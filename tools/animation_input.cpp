#include "animation_input.h"

#include "mocap/bvh.h"
#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "motion_input.h"
#include "util/error.h"
#include "web_page.h"

namespace tclvm::cli {

std::string animation_from_file(const std::string& file, const std::string& asf_flag, double fps_flag) {
  const std::string ext = extension_of(file);
  const std::string name = std::filesystem::path(file).filename().string();
  if (ext == ".bvh") {
    const mocap::Bvh b = mocap::read_bvh(file);
    if (b.frames.rows() == 0) throw Error(file + ": the BVH has no frames");
    std::vector<std::string> joints;
    std::vector<int> parents;
    for (const auto& j : b.joints) {
      joints.push_back(j.name);
      parents.push_back(j.parent);
    }
    const double fps = fps_flag > 0 ? fps_flag : 1.0 / b.frame_time;
    return animation_json(name, joints, parents, mocap::bvh_positions(b), fps);
  }
  if (ext == ".amc") {
    const mocap::Skeleton s = mocap::read_asf(skeleton_for_amc(file, asf_flag));
    mocap::Motion m = mocap::read_amc(file, s);
    if (m.frame_count() == 0) throw Error(file + ": the AMC has no frames");
    // Joint 0 is the root, joint 1 + b ends bone b (kinematics.h: joint_positions).
    std::vector<int> parents{-1};
    for (const auto& bone : s.bones) parents.push_back(bone.parent + 1);
    return animation_json(name, mocap::joint_names(s), parents, mocap::joint_positions(s, m),
                          amc_frame_rate(file, fps_flag).first);
  }
  throw Error(file + ": expected a .bvh or .amc motion (got '" + ext + "')");
}

}  // namespace tclvm::cli
