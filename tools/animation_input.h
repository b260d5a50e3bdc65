#pragma once
// A motion file (BVH, or AMC with its ASF) as world joint positions for a page's player
// (`tclvm view`, and the true motion beside an overlaid trajectory in `tclvm explore`).
#include <string>

namespace tclvm::cli {

// The animation JSON (web_page.h: animation_json) of `file`: a .bvh through BVH forward
// kinematics, an .amc against `asf_flag` or the skeleton its header names. `fps_flag` > 0
// overrides the frame rate (a BVH's Frame Time; an AMC's folder rule otherwise).
// tclvm::Error naming the file for another extension, a parse error or no frames.
std::string animation_from_file(const std::string& file, const std::string& asf_flag, double fps_flag);

}  // namespace tclvm::cli
