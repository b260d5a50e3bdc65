#pragma once
// The Acclaim skeleton (ASF) and the channel vector that a motion (AMC) fills.
#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace tclvm::mocap {

struct Bone {
  int id = 0;                       // ASF `id`
  std::string name;
  Eigen::Vector3d direction{0, 0, 0};  // unit vector, in the bone's parent-aligned frame (ASF)
  double length = 0;                // in ASF length units (after :units length scaling? no: as written)
  Eigen::Vector3d axis{0, 0, 0};    // ASF `axis` angles (degrees when :units angle deg)
  std::string axis_order = "XYZ";   // ASF `axis` order token
  std::vector<std::string> dofs;    // lower case, in `dof` line order: "rx", "ry", "rz", "tx", "ty", "tz", "l"
  std::vector<std::pair<double, double>> limits;  // one per dof
  int parent = -1;                  // index into Skeleton::bones; -1 for children of the root
  std::vector<int> children;        // indices into Skeleton::bones
};

struct Skeleton {
  std::string name;                 // ASF `:name`
  std::string version = "1.10";     // ASF `:version`
  std::filesystem::path source;     // the file it was read from (empty when generated)
  double mass_unit = 1.0;           // :units mass
  double length_unit = 1.0;         // :units length
  bool angles_in_degrees = true;    // :units angle deg|rad
  // :root
  std::vector<std::string> root_order;  // upper case, e.g. TX TY TZ RX RY RZ
  std::string root_axis = "XYZ";
  Eigen::Vector3d root_position{0, 0, 0};
  Eigen::Vector3d root_orientation{0, 0, 0};
  std::vector<int> root_children;   // bones attached to the root in :hierarchy
  // :bonedata, in file order (the order of the channel vector).
  std::vector<Bone> bones;

  // Index of the bone with this name, or -1.
  int find_bone(const std::string& name) const;
  // Number of channels: root_order.size() + every bone's dofs.
  int channel_count() const;
  // "root.tx", ..., "lfemur.rx", ...: root then every bone's dofs in :bonedata order.
  std::vector<std::string> channel_names() const;
  // First channel of bone b in the channel vector (-1 when the bone has no dofs).
  int channel_offset(int bone) const;
};

// Parses an ASF file; ParseError (file, line, what was expected) on malformed input.
Skeleton read_asf(const std::filesystem::path& file);
Skeleton parse_asf(const std::string& text, const std::string& file_name);
// Writes the skeleton back as ASF text (used by the embedded default and tests).
std::string format_asf(const Skeleton& skeleton);

}  // namespace tclvm::mocap
