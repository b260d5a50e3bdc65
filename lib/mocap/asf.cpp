// Acclaim skeleton (ASF) reader and writer. Strict: every malformed line is a ParseError
// naming the file, the line and what was expected there.
#include <algorithm>
#include <cctype>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>
#include <sstream>

#include "mocap/skeleton.h"
#include "mocap/text.h"
#include "util/error.h"

namespace tclvm::mocap {

namespace {

using text::quote;
using Tokens = std::vector<std::string_view>;

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}
std::string upper(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

bool is_axis_order(const std::string& s) {
  if (s.size() != 3) return false;
  std::string sorted = s;
  std::sort(sorted.begin(), sorted.end());
  return sorted == "XYZ";
}

class AsfParser {
 public:
  AsfParser(const std::string& text, const std::string& file) : file_(file), lines_(text::split_lines(text)) {}

  Skeleton parse() {
    skeleton_.source = file_;
    bool any = false;
    Tokens t;
    for (const auto& line : lines_) {
      line_ = line.number;
      text::tokens(line.content, t);
      if (t.empty() || t[0].front() == '#') continue;
      any = true;
      if (t[0].front() == ':') {
        keyword(t);
      } else {
        content(t, line.content);
      }
    }
    line_ = lines_.empty() ? 1 : lines_.back().number;
    if (!any) fail("empty file: expected an ASF skeleton (:version, :units, :root, :bonedata, :hierarchy)");
    if (in_bone_) fail("end of file inside the bone that begins at line " + std::to_string(bone_line_) + ": expected 'end'");
    if (section_ == Section::Hierarchy && hierarchy_begun_ && !hierarchy_ended_)
      fail("end of file inside :hierarchy: expected 'end'");
    if (!saw_root_) fail("missing :root section: expected ':root' with 'order', 'axis', 'position', 'orientation'");
    if (skeleton_.root_order.empty()) fail_at(root_line_, ":root has no 'order' line: expected e.g. 'order TX TY TZ RX RY RZ'");
    if (!saw_bonedata_) fail("missing :bonedata section");
    if (!saw_hierarchy_) fail("missing :hierarchy section");
    build_hierarchy();
    return std::move(skeleton_);
  }

 private:
  enum class Section { None, Version, Name, Units, Documentation, Root, Bonedata, Hierarchy };

  [[noreturn]] void fail(const std::string& message) const { throw ParseError(file_, line_, message); }
  [[noreturn]] void fail_at(long line, const std::string& message) const { throw ParseError(file_, line, message); }

  double number(std::string_view token, const std::string& what, bool allow_infinite = false) const {
    const auto v = text::to_double(token, allow_infinite);
    if (!v) fail("expected a number for " + what + ", got " + quote(token));
    return *v;
  }

  Eigen::Vector3d vector3(const Tokens& t, std::size_t from, const std::string& what) const {
    if (t.size() < from + 3) fail("expected 3 numbers for " + what + ", got " + std::to_string(t.size() - from));
    return {number(t[from], what + " x"), number(t[from + 1], what + " y"), number(t[from + 2], what + " z")};
  }

  void expect_count(const Tokens& t, std::size_t n, const std::string& what) const {
    if (t.size() != n)
      fail("expected " + what + " (" + std::to_string(n - 1) + " value" + (n == 2 ? "" : "s") + " after '" +
           std::string(t[0]) + "'), got " + std::to_string(t.size() - 1));
  }

  void keyword(const Tokens& t) {
    if (in_bone_) fail("expected 'end' closing the bone that begins at line " + std::to_string(bone_line_) + ", got " + quote(t[0]));
    if (section_ == Section::Hierarchy && hierarchy_begun_ && !hierarchy_ended_)
      fail("expected 'end' closing :hierarchy, got " + quote(t[0]));
    const std::string k = lower(t[0]);
    if (k == ":version") {
      expect_count(t, 2, "':version N'");
      skeleton_.version = std::string(t[1]);
      section_ = Section::Version;
    } else if (k == ":name") {
      if (t.size() < 2) fail("expected a name after ':name'");
      std::string name(t[1]);
      for (std::size_t i = 2; i < t.size(); ++i) name += " " + std::string(t[i]);
      skeleton_.name = name;
      section_ = Section::Name;
    } else if (k == ":units") {
      section_ = Section::Units;
    } else if (k == ":documentation") {
      section_ = Section::Documentation;
    } else if (k == ":root") {
      if (saw_root_) fail("second :root section (the first is at line " + std::to_string(root_line_) + ")");
      saw_root_ = true;
      root_line_ = line_;
      section_ = Section::Root;
    } else if (k == ":bonedata") {
      if (saw_bonedata_) fail("second :bonedata section");
      saw_bonedata_ = true;
      section_ = Section::Bonedata;
    } else if (k == ":hierarchy") {
      if (saw_hierarchy_) fail("second :hierarchy section");
      if (!saw_bonedata_) fail(":hierarchy before :bonedata: expected :bonedata first");
      saw_hierarchy_ = true;
      section_ = Section::Hierarchy;
    } else {
      fail("unknown section " + quote(t[0]) +
           ": expected one of :version, :name, :units, :documentation, :root, :bonedata, :hierarchy");
    }
  }

  void content(const Tokens& t, std::string_view raw) {
    switch (section_) {
      case Section::None:
      case Section::Version:
      case Section::Name:
        fail("expected a section keyword (':version', ':units', ':root', ...), got " + quote(t[0]));
      case Section::Documentation:
        return;  // free text
      case Section::Units:
        return units(t);
      case Section::Root:
        return root(t);
      case Section::Bonedata:
        return bonedata(t, raw);
      case Section::Hierarchy:
        return hierarchy(t);
    }
  }

  void units(const Tokens& t) {
    const std::string k = lower(t[0]);
    if (k == "mass") {
      expect_count(t, 2, "'mass VALUE'");
      skeleton_.mass_unit = number(t[1], "mass unit");
    } else if (k == "length") {
      expect_count(t, 2, "'length VALUE'");
      skeleton_.length_unit = number(t[1], "length unit");
    } else if (k == "angle") {
      expect_count(t, 2, "'angle deg|rad'");
      const std::string a = lower(t[1]);
      if (a == "deg" || a == "degree" || a == "degrees") {
        skeleton_.angles_in_degrees = true;
      } else if (a == "rad" || a == "radian" || a == "radians") {
        skeleton_.angles_in_degrees = false;
      } else {
        fail("expected 'deg' or 'rad' after 'angle', got " + quote(t[1]));
      }
    } else {
      fail("expected 'mass', 'length' or 'angle' in :units, got " + quote(t[0]));
    }
  }

  void root(const Tokens& t) {
    const std::string k = lower(t[0]);
    if (k == "order") {
      if (t.size() < 2) fail("expected root channels after 'order' (TX TY TZ RX RY RZ)");
      skeleton_.root_order.clear();
      std::set<std::string> seen;
      for (std::size_t i = 1; i < t.size(); ++i) {
        const std::string c = upper(t[i]);
        if (c != "TX" && c != "TY" && c != "TZ" && c != "RX" && c != "RY" && c != "RZ")
          fail("expected a root channel (TX TY TZ RX RY RZ) in 'order', got " + quote(t[i]));
        if (!seen.insert(c).second) fail("root channel " + c + " appears twice in 'order'");
        skeleton_.root_order.push_back(c);
      }
    } else if (k == "axis") {
      expect_count(t, 2, "'axis ORDER'");
      const std::string a = upper(t[1]);
      if (!is_axis_order(a)) fail("expected a rotation order (a permutation of XYZ) after 'axis', got " + quote(t[1]));
      skeleton_.root_axis = a;
    } else if (k == "position") {
      expect_count(t, 4, "'position X Y Z'");
      skeleton_.root_position = vector3(t, 1, "root position");
    } else if (k == "orientation") {
      expect_count(t, 4, "'orientation X Y Z'");
      skeleton_.root_orientation = vector3(t, 1, "root orientation");
    } else {
      fail("expected 'order', 'axis', 'position' or 'orientation' in :root, got " + quote(t[0]));
    }
  }

  // Limits: "(lo hi)" pairs, possibly several per line and continued on following lines.
  void limit_values(std::string_view raw, bool first_line) {
    std::string s(raw);
    if (first_line) {
      const auto pos = lower(s).find("limits");
      s = s.substr(pos + 6);
    }
    // Check the parenthesis structure, then read the numbers inside.
    int depth = 0;
    std::string inner;
    for (char c : s) {
      if (c == '(') {
        if (depth != 0) fail("expected ')' before '(' in limits");
        depth = 1;
        inner += ' ';
      } else if (c == ')') {
        if (depth != 1) fail("expected '(' before ')' in limits");
        depth = 0;
        inner += " ; ";
      } else {
        if (depth == 0 && !std::isspace(static_cast<unsigned char>(c)))
          fail("expected limits as '(LOW HIGH)', got " + quote(text::tokens(s).empty() ? s : std::string(text::tokens(s)[0])));
        inner += c;
      }
    }
    if (depth != 0) fail("expected ')' closing a limits pair");
    std::vector<double> pair;
    for (auto tok : text::tokens(inner)) {
      if (tok == ";") {
        if (pair.size() != 2) fail("expected 2 numbers in a limits pair '(LOW HIGH)', got " + std::to_string(pair.size()));
        bone_.limits.emplace_back(pair[0], pair[1]);
        pair.clear();
      } else {
        pair.push_back(number(tok, "a limit of bone " + quote(bone_.name), true));
      }
    }
    if (first_line && bone_.limits.empty()) fail("expected at least one '(LOW HIGH)' after 'limits'");
  }

  void bonedata(const Tokens& t, std::string_view raw) {
    const std::string k = lower(t[0]);
    if (!in_bone_) {
      if (k != "begin") fail("expected 'begin' starting a bone in :bonedata, got " + quote(t[0]));
      if (t.size() != 1) fail("expected nothing after 'begin', got " + quote(t[1]));
      in_bone_ = true;
      bone_ = Bone{};
      bone_line_ = line_;
      has_id_ = has_name_ = in_limits_ = has_limits_ = false;
      return;
    }
    if (in_limits_ && t[0].front() == '(') return limit_values(raw, false);
    in_limits_ = false;
    if (k == "end") {
      if (t.size() != 1) fail("expected nothing after 'end', got " + quote(t[1]));
      finish_bone();
    } else if (k == "id") {
      expect_count(t, 2, "'id N'");
      const auto v = text::to_long(t[1]);
      if (!v) fail("expected an integer bone id, got " + quote(t[1]));
      bone_.id = static_cast<int>(*v);
      has_id_ = true;
    } else if (k == "name") {
      expect_count(t, 2, "'name NAME'");
      bone_.name = std::string(t[1]);
      has_name_ = true;
    } else if (k == "direction") {
      expect_count(t, 4, "'direction X Y Z'");
      bone_.direction = vector3(t, 1, "direction");
    } else if (k == "length") {
      expect_count(t, 2, "'length VALUE'");
      bone_.length = number(t[1], "length");
    } else if (k == "axis") {
      expect_count(t, 5, "'axis X Y Z ORDER'");
      bone_.axis = vector3(t, 1, "axis");
      const std::string a = upper(t[4]);
      if (!is_axis_order(a)) fail("expected a rotation order (a permutation of XYZ) after the axis angles, got " + quote(t[4]));
      bone_.axis_order = a;
    } else if (k == "dof") {
      if (t.size() < 2) fail("expected degrees of freedom after 'dof' (rx ry rz tx ty tz l)");
      bone_.dofs.clear();
      std::set<std::string> seen;
      for (std::size_t i = 1; i < t.size(); ++i) {
        const std::string d = lower(t[i]);
        if (d != "rx" && d != "ry" && d != "rz" && d != "tx" && d != "ty" && d != "tz" && d != "l")
          fail("expected a degree of freedom (rx ry rz tx ty tz l), got " + quote(t[i]));
        if (!seen.insert(d).second) fail("degree of freedom " + d + " appears twice in 'dof'");
        bone_.dofs.push_back(d);
      }
    } else if (k == "limits") {
      if (has_limits_) fail("second 'limits' in the bone that begins at line " + std::to_string(bone_line_));
      has_limits_ = true;
      in_limits_ = true;
      limit_values(raw, true);
    } else if (k == "bodymass" || k == "cofmass") {
      // Optional Acclaim fields tclvm has no use for; the values must still be numbers.
      expect_count(t, 2, "'" + k + " VALUE'");
      number(t[1], k);
    } else {
      fail("expected a bone field (id, name, direction, length, axis, dof, limits, end), got " + quote(t[0]));
    }
  }

  void finish_bone() {
    if (!has_name_) fail("the bone that begins at line " + std::to_string(bone_line_) + " has no 'name'");
    if (!has_id_) fail("bone " + quote(bone_.name) + " has no 'id'");
    if (bone_.name == "root") fail("a bone in :bonedata is named 'root', which names the root");
    const auto [known, added] = bone_index_.try_emplace(bone_.name, static_cast<int>(skeleton_.bones.size()));
    if (!added)
      fail("bone " + quote(bone_.name) + " is defined twice in :bonedata (first at line " +
           std::to_string(bone_lines_[known->second]) + ")");
    if (!(bone_.length >= 0))
      fail("bone " + quote(bone_.name) + " has length " + text::format_double(bone_.length) + ": expected >= 0");
    if (bone_.length > 0 && bone_.direction.squaredNorm() == 0)
      fail("bone " + quote(bone_.name) + " has direction 0 0 0 and length " + text::format_double(bone_.length) +
           ": a bone of non-zero length needs a non-zero direction");
    if (has_limits_ && bone_.limits.size() != bone_.dofs.size())
      fail("bone " + quote(bone_.name) + " has " + std::to_string(bone_.dofs.size()) + " dof but " +
           std::to_string(bone_.limits.size()) + " limits: expected one '(LOW HIGH)' per dof");
    if (!has_limits_) {
      // No limits written: unbounded, which is what Acclaim means by their absence.
      const double inf = std::numeric_limits<double>::infinity();
      bone_.limits.assign(bone_.dofs.size(), {-inf, inf});
    }
    skeleton_.bones.push_back(std::move(bone_));
    bone_lines_.push_back(bone_line_);
    in_bone_ = false;
  }

  void hierarchy(const Tokens& t) {
    const std::string k = lower(t[0]);
    if (!hierarchy_begun_) {
      if (k != "begin" || t.size() != 1) fail("expected 'begin' opening :hierarchy, got " + quote(t[0]));
      hierarchy_begun_ = true;
      return;
    }
    if (hierarchy_ended_) fail("expected a section keyword after the end of :hierarchy, got " + quote(t[0]));
    if (k == "end" && t.size() == 1) {
      hierarchy_ended_ = true;
      return;
    }
    if (t.size() < 2) fail("expected 'PARENT CHILD...' in :hierarchy, got only " + quote(t[0]));
    std::vector<std::string> entry;
    for (auto tok : t) entry.emplace_back(tok);
    hierarchy_lines_.push_back({line_, std::move(entry)});
  }

  // Hash look-up: a linear Skeleton::find_bone per entry made 10^5 bones take minutes.
  int find_bone(const std::string& name) const {
    const auto it = bone_index_.find(name);
    return it == bone_index_.end() ? -1 : it->second;
  }

  void build_hierarchy() {
    if (!hierarchy_ended_) fail(":hierarchy has no 'begin' ... 'end' block");
    const int n = static_cast<int>(skeleton_.bones.size());
    std::vector<long> attached_at(n, 0);
    for (const auto& [line, entry] : hierarchy_lines_) {
      int parent = -1;
      if (entry[0] != "root") {
        parent = find_bone(entry[0]);
        if (parent < 0) fail_at(line, "unknown bone " + quote(entry[0]) + " in :hierarchy: expected 'root' or a bone of :bonedata");
      }
      for (std::size_t i = 1; i < entry.size(); ++i) {
        if (entry[i] == "root") fail_at(line, "'root' cannot be the child of " + quote(entry[0]) + " in :hierarchy");
        const int child = find_bone(entry[i]);
        if (child < 0) fail_at(line, "unknown bone " + quote(entry[i]) + " in :hierarchy: expected a bone of :bonedata");
        if (child == parent) fail_at(line, "bone " + quote(entry[i]) + " is its own parent in :hierarchy");
        if (attached_at[child] != 0)
          fail_at(line, "bone " + quote(entry[i]) + " has a second parent in :hierarchy (first attached at line " +
                            std::to_string(attached_at[child]) + ")");
        attached_at[child] = line;
        skeleton_.bones[child].parent = parent;
        if (parent < 0) {
          skeleton_.root_children.push_back(child);
        } else {
          skeleton_.bones[parent].children.push_back(child);
        }
      }
    }
    for (int b = 0; b < n; ++b)
      if (attached_at[b] == 0)
        fail_at(bone_lines_[b], "bone " + quote(skeleton_.bones[b].name) + " is not attached to anything in :hierarchy");
    // Every bone must hang from the root; a cycle (a -> b -> a) would not.
    std::vector<bool> reached(n, false);
    std::vector<int> stack(skeleton_.root_children.begin(), skeleton_.root_children.end());
    while (!stack.empty()) {
      const int b = stack.back();
      stack.pop_back();
      reached[b] = true;
      for (int c : skeleton_.bones[b].children) stack.push_back(c);
    }
    for (int b = 0; b < n; ++b)
      if (!reached[b])
        fail_at(attached_at[b], "bone " + quote(skeleton_.bones[b].name) +
                                    " is not connected to the root in :hierarchy (a cycle)");
  }

  std::string file_;
  std::vector<text::Line> lines_;
  long line_ = 0;
  Skeleton skeleton_;
  Section section_ = Section::None;
  bool saw_root_ = false, saw_bonedata_ = false, saw_hierarchy_ = false;
  long root_line_ = 0;
  bool in_bone_ = false, has_id_ = false, has_name_ = false, in_limits_ = false, has_limits_ = false;
  long bone_line_ = 0;
  Bone bone_;
  std::vector<long> bone_lines_;
  std::unordered_map<std::string, int> bone_index_;  // name -> index into skeleton_.bones
  bool hierarchy_begun_ = false, hierarchy_ended_ = false;
  std::vector<std::pair<long, std::vector<std::string>>> hierarchy_lines_;
};

std::string vec3(const Eigen::Vector3d& v) {
  return text::format_double(v.x()) + " " + text::format_double(v.y()) + " " + text::format_double(v.z());
}

}  // namespace

Skeleton parse_asf(const std::string& content, const std::string& file_name) {
  return AsfParser(content, file_name).parse();
}

Skeleton read_asf(const std::filesystem::path& file) {
  Skeleton s = parse_asf(text::read_file(file, "ASF skeleton"), file.string());
  s.source = file;
  return s;
}

std::string format_asf(const Skeleton& s) {
  std::ostringstream o;
  o << "# ASF written by tclvm\n";
  o << ":version " << (s.version.empty() ? "1.10" : s.version) << "\n";
  o << ":name " << (s.name.empty() ? "tclvm" : s.name) << "\n";
  o << ":units\n";
  o << "  mass " << text::format_double(s.mass_unit) << "\n";
  o << "  length " << text::format_double(s.length_unit) << "\n";
  o << "  angle " << (s.angles_in_degrees ? "deg" : "rad") << "\n";
  o << ":documentation\n  written by tclvm\n";
  o << ":root\n";
  o << "  order";
  for (const auto& r : s.root_order) o << " " << r;
  o << "\n  axis " << s.root_axis << "\n";
  o << "  position " << vec3(s.root_position) << "\n";
  o << "  orientation " << vec3(s.root_orientation) << "\n";
  o << ":bonedata\n";
  for (const auto& b : s.bones) {
    if (b.limits.size() != b.dofs.size())
      throw Error("format_asf: bone '" + b.name + "' has " + std::to_string(b.dofs.size()) + " dofs but " +
                  std::to_string(b.limits.size()) + " limits");
    o << "  begin\n";
    o << "    id " << b.id << "\n";
    o << "    name " << b.name << "\n";
    o << "    direction " << vec3(b.direction) << "\n";
    o << "    length " << text::format_double(b.length) << "\n";
    o << "    axis " << vec3(b.axis) << " " << b.axis_order << "\n";
    if (!b.dofs.empty()) {
      o << "    dof";
      for (const auto& d : b.dofs) o << " " << d;
      o << "\n";
      for (std::size_t i = 0; i < b.limits.size(); ++i)
        o << (i == 0 ? "    limits " : "           ") << "(" << text::format_double(b.limits[i].first) << " "
          << text::format_double(b.limits[i].second) << ")\n";
    }
    o << "  end\n";
  }
  o << ":hierarchy\n  begin\n";
  if (!s.root_children.empty()) {
    o << "    root";
    for (int c : s.root_children) o << " " << s.bones.at(c).name;
    o << "\n";
  }
  for (const auto& b : s.bones) {
    if (b.children.empty()) continue;
    o << "    " << b.name;
    for (int c : b.children) o << " " << s.bones.at(c).name;
    o << "\n";
  }
  o << "  end\n";
  return o.str();
}

}  // namespace tclvm::mocap
