#include <cctype>

#include "mocap/skeleton.h"

namespace tclvm::mocap {

int Skeleton::find_bone(const std::string& bone_name) const {
  for (std::size_t i = 0; i < bones.size(); ++i)
    if (bones[i].name == bone_name) return static_cast<int>(i);
  return -1;
}

int Skeleton::channel_count() const {
  std::size_t n = root_order.size();
  for (const auto& b : bones) n += b.dofs.size();
  return static_cast<int>(n);
}

std::vector<std::string> Skeleton::channel_names() const {
  std::vector<std::string> names;
  names.reserve(channel_count());
  for (const auto& r : root_order) {
    std::string lower = r;
    for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    names.push_back("root." + lower);
  }
  for (const auto& b : bones)
    for (const auto& d : b.dofs) names.push_back(b.name + "." + d);
  return names;
}

int Skeleton::channel_offset(int bone) const {
  if (bone < 0 || bone >= static_cast<int>(bones.size()) || bones[bone].dofs.empty()) return -1;
  std::size_t offset = root_order.size();
  for (int i = 0; i < bone; ++i) offset += bones[i].dofs.size();
  return static_cast<int>(offset);
}

}  // namespace tclvm::mocap
