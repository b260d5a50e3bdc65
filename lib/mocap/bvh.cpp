#include "mocap/bvh.h"

#include <cmath>
#include <numbers>
#include <unordered_map>

#include "mocap/kinematics.h"
#include "mocap/text.h"
#include "util/error.h"

namespace tclvm::mocap {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Token {
  std::string_view text;
  long line;
};

// Walks the HIERARCHY section token by token, remembering lines for messages.
class HierarchyParser {
 public:
  HierarchyParser(const std::vector<text::Line>& lines, const std::string& file)
      : lines_(lines), file_(file) {}

  // Index of the line after the hierarchy's last token (where MOTION must start).
  size_t parse(Bvh& bvh) {
    expect_word("HIERARCHY");
    expect_word("ROOT");
    parse_joint(bvh, -1);
    return line_index_;
  }

 private:
  bool fill() {
    while (pos_ >= current_.size()) {
      if (line_index_ >= lines_.size()) return false;
      const auto& line = lines_[line_index_++];
      current_.clear();
      for (auto t : text::tokens(line.content)) current_.push_back({t, line.number});
      pos_ = 0;
    }
    return true;
  }
  long last_line() const { return lines_.empty() ? 1 : lines_.back().number; }
  Token next(const char* expected) {
    if (!fill()) throw ParseError(file_, last_line(), std::string("expected ") + expected + ", got end of file");
    return current_[pos_++];
  }
  void expect_word(const char* word) {
    const Token t = next(word);
    if (t.text != word)
      throw ParseError(file_, t.line, std::string("expected ") + word + ", got " + text::quote(t.text));
  }
  double number(const char* what) {
    const Token t = next(what);
    const auto v = text::to_double(t.text);
    if (!v) throw ParseError(file_, t.line, std::string("expected ") + what + " (a number), got " + text::quote(t.text));
    return *v;
  }
  Eigen::Vector3d offset() {
    expect_word("OFFSET");
    Eigen::Vector3d o;
    for (int i = 0; i < 3; ++i) o[i] = number("an OFFSET coordinate");
    return o;
  }

  // Iterative, with the open joints on an explicit stack: a recursion per joint let a
  // 12,809-deep file overflow the call stack.
  void parse_joint(Bvh& bvh, int parent) {
    std::vector<int> open;  // joints whose '}' is still to come
    open.push_back(begin_joint(bvh, parent));
    while (!open.empty()) {
      const int index = open.back();
      const Token t = next("JOINT, End Site or '}'");
      if (t.text == "}") {
        open.pop_back();
      } else if (t.text == "JOINT") {
        open.push_back(begin_joint(bvh, index));
      } else if (t.text == "End") {
        expect_word("Site");
        expect_word("{");
        BvhJoint end;
        end.name = bvh.joints[index].name + "/End Site";
        end.parent = index;
        end.end_site = true;
        end.offset = offset();
        end.first_channel = channels_;
        expect_word("}");
        bvh.joints.push_back(end);
      } else {
        throw ParseError(file_, t.line, "expected JOINT, End Site or '}', got " + text::quote(t.text));
      }
    }
  }

  // Reads "NAME { OFFSET x y z CHANNELS n ..." and appends the joint; returns its index.
  int begin_joint(Bvh& bvh, int parent) {
    const Token name = next("a joint name");
    if (name.text == "{") throw ParseError(file_, name.line, "expected a joint name, got '{'");
    const int index = static_cast<int>(bvh.joints.size());
    // A hash set: comparing with every earlier joint took 58 s for 10^5 joints.
    const auto [at, inserted] = joint_lines_.emplace(std::string(name.text), name.line);
    if (!inserted)
      throw ParseError(file_, name.line, "duplicate joint name " + text::quote(name.text) + " (first at line " +
                                             std::to_string(at->second) + ")");
    bvh.joints.push_back({});
    bvh.joints[index].name = std::string(name.text);
    bvh.joints[index].parent = parent;
    expect_word("{");
    bvh.joints[index].offset = offset();
    expect_word("CHANNELS");
    const Token count = next("the number of channels");
    const auto n = text::to_long(count.text);
    if (!n || *n < 0 || *n > 6)
      throw ParseError(file_, count.line, "expected a channel count 0..6, got " + text::quote(count.text));
    bvh.joints[index].first_channel = channels_;
    for (long c = 0; c < *n; ++c) {
      const Token ch = next("a channel name");
      static const std::pair<const char*, BvhChannel> kNames[] = {
          {"Xposition", BvhChannel::Xposition}, {"Yposition", BvhChannel::Yposition},
          {"Zposition", BvhChannel::Zposition}, {"Xrotation", BvhChannel::Xrotation},
          {"Yrotation", BvhChannel::Yrotation}, {"Zrotation", BvhChannel::Zrotation}};
      bool found = false;
      for (const auto& [word, value] : kNames)
        if (ch.text == word) {
          bvh.joints[index].channels.push_back(value);
          found = true;
        }
      if (!found)
        throw ParseError(file_, ch.line, "expected a channel name (Xposition Yposition Zposition Xrotation "
                                         "Yrotation Zrotation), got " + text::quote(ch.text));
    }
    channels_ += static_cast<int>(*n);
    return index;
  }

  const std::vector<text::Line>& lines_;
  const std::string& file_;
  size_t line_index_ = 0;
  std::vector<Token> current_;
  size_t pos_ = 0;
  int channels_ = 0;
  std::unordered_map<std::string, long> joint_lines_;  // joint name -> line it is named on
};

bool blank(std::string_view s) { return text::tokens(s).empty(); }

Eigen::Matrix3d channel_rotation(BvhChannel c, double degrees) {
  switch (c) {
    case BvhChannel::Xrotation: return axis_rotation('X', degrees * kDeg);
    case BvhChannel::Yrotation: return axis_rotation('Y', degrees * kDeg);
    case BvhChannel::Zrotation: return axis_rotation('Z', degrees * kDeg);
    default: return Eigen::Matrix3d::Identity();
  }
}

}  // namespace

const char* bvh_channel_name(BvhChannel c) {
  switch (c) {
    case BvhChannel::Xposition: return "Xposition";
    case BvhChannel::Yposition: return "Yposition";
    case BvhChannel::Zposition: return "Zposition";
    case BvhChannel::Xrotation: return "Xrotation";
    case BvhChannel::Yrotation: return "Yrotation";
    case BvhChannel::Zrotation: return "Zrotation";
  }
  return "?";
}

int Bvh::channel_count() const {
  int n = 0;
  for (const auto& j : joints) n += static_cast<int>(j.channels.size());
  return n;
}

std::vector<std::string> Bvh::channel_names() const {
  std::vector<std::string> out;
  for (const auto& j : joints)
    for (const auto c : j.channels) out.push_back(j.name + "." + bvh_channel_name(c));
  return out;
}

int Bvh::find_joint(const std::string& name) const {
  for (size_t j = 0; j < joints.size(); ++j)
    if (!joints[j].end_site && joints[j].name == name) return static_cast<int>(j);
  return -1;
}

Bvh parse_bvh(const std::string& content, const std::string& file) {
  const auto lines = text::split_lines(content);
  bool any = false;
  for (const auto& l : lines) any = any || !blank(l.content);
  if (!any) throw ParseError(file, 1, "expected HIERARCHY, got an empty file");
  Bvh bvh;
  HierarchyParser hierarchy(lines, file);
  size_t i = hierarchy.parse(bvh);
  const int C = bvh.channel_count();

  auto next_line = [&](const char* expected) -> const text::Line& {
    while (i < lines.size() && blank(lines[i].content)) ++i;
    if (i >= lines.size())
      throw ParseError(file, lines.empty() ? 1 : lines.back().number,
                       std::string("expected ") + expected + ", got end of file");
    return lines[i++];
  };
  {
    const auto& l = next_line("MOTION");
    const auto t = text::tokens(l.content);
    if (t.size() != 1 || t[0] != "MOTION")
      throw ParseError(file, l.number, "expected MOTION, got " + text::quote(l.content));
  }
  long frames = 0;
  {
    const auto& l = next_line("Frames: N");
    const auto t = text::tokens(l.content);
    const auto n = t.size() == 2 && t[0] == "Frames:" ? text::to_long(t[1]) : std::nullopt;
    if (!n || *n < 0) throw ParseError(file, l.number, "expected 'Frames: N' (N >= 0), got " + text::quote(l.content));
    // Each frame is a line: a count beyond the lines left is refused before any allocation
    // (Frames: 1000000000 was a bare std::bad_alloc).
    const long lines_left = static_cast<long>(lines.size() - i);
    if (*n > lines_left)
      throw ParseError(file, l.number, "'Frames: " + std::to_string(*n) + "' but the file has only " +
                                           std::to_string(lines_left) + " lines after it");
    frames = *n;
  }
  {
    const auto& l = next_line("Frame Time: SECONDS");
    const auto t = text::tokens(l.content);
    const auto v = t.size() == 3 && t[0] == "Frame" && t[1] == "Time:" ? text::to_double(t[2]) : std::nullopt;
    if (!v || !(*v > 0))
      throw ParseError(file, l.number, "expected 'Frame Time: SECONDS' (> 0), got " + text::quote(l.content));
    bvh.frame_time = *v;
  }
  bvh.frames.resize(frames, C);
  for (long f = 0; f < frames; ++f) {
    while (i < lines.size() && blank(lines[i].content)) ++i;
    if (i >= lines.size())
      throw ParseError(file, lines.back().number, "expected " + std::to_string(frames) +
                                                      " frames (the Frames: line), got " + std::to_string(f));
    const auto& l = next_line("a frame");
    const auto t = text::tokens(l.content);
    if (static_cast<int>(t.size()) != C)
      throw ParseError(file, l.number, "expected " + std::to_string(C) + " channel values in frame " +
                                           std::to_string(f + 1) + ", got " + std::to_string(t.size()));
    for (int c = 0; c < C; ++c) {
      const auto v = text::to_double(t[c]);
      if (!v) throw ParseError(file, l.number, "expected a number for channel " + std::to_string(c + 1) +
                                                   " of frame " + std::to_string(f + 1) + ", got " + text::quote(t[c]));
      bvh.frames(f, c) = *v;
    }
  }
  while (i < lines.size()) {
    if (!blank(lines[i].content))
      throw ParseError(file, lines[i].number, "expected end of file after " + std::to_string(frames) +
                                                  " frames, got " + text::quote(lines[i].content));
    ++i;
  }
  return bvh;
}

Bvh read_bvh(const std::filesystem::path& file) {
  return parse_bvh(text::read_file(file, "BVH motion"), file.string());
}

namespace {
// What format_bvh writes must read back (parse_bvh takes numbers only): a scale of 1e308
// made offsets of inf, written as "inf" and then refused by the reader.
void require_finite(const Bvh& bvh) {
  for (const BvhJoint& j : bvh.joints)
    if (!j.offset.allFinite())
      throw Error("BVH: joint '" + j.name + "' has OFFSET " + text::format_double(j.offset.x()) + " " +
                  text::format_double(j.offset.y()) + " " + text::format_double(j.offset.z()) +
                  ", not finite (lengths scaled past the range of a double?)");
  if (!(bvh.frame_time > 0) || !std::isfinite(bvh.frame_time))
    throw Error("BVH: frame time " + text::format_double(bvh.frame_time) + ", expected a finite number > 0");
  for (long f = 0; f < bvh.frames.rows(); ++f)
    for (long c = 0; c < bvh.frames.cols(); ++c)
      if (!std::isfinite(bvh.frames(f, c)))
        throw Error("BVH: frame " + std::to_string(f + 1) + ", channel " + std::to_string(c + 1) + " is " +
                    text::format_double(bvh.frames(f, c)) + ", not finite");
}
}  // namespace

std::string format_bvh(const Bvh& bvh) {
  require_finite(bvh);
  std::string out = "HIERARCHY\n";
  auto vec = [](const Eigen::Vector3d& v) {
    return text::format_double(v.x()) + " " + text::format_double(v.y()) + " " + text::format_double(v.z());
  };
  // Depth-first: close a joint's brace once its subtree is written.
  std::vector<int> open;  // stack of joint indices with an open brace
  auto close_to = [&](int parent) {
    while (!open.empty() && open.back() != parent) {
      open.pop_back();
      out += std::string(open.size(), '\t') + "}\n";
    }
  };
  for (size_t j = 0; j < bvh.joints.size(); ++j) {
    const BvhJoint& joint = bvh.joints[j];
    close_to(joint.parent);
    const std::string ind(open.size(), '\t');
    if (joint.end_site) {
      out += ind + "End Site\n" + ind + "{\n" + ind + "\tOFFSET " + vec(joint.offset) + "\n" + ind + "}\n";
      continue;
    }
    out += ind + (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + "\n" + ind + "{\n";
    out += ind + "\tOFFSET " + vec(joint.offset) + "\n";
    out += ind + "\tCHANNELS " + std::to_string(joint.channels.size());
    for (auto c : joint.channels) out += std::string(" ") + bvh_channel_name(c);
    out += "\n";
    open.push_back(static_cast<int>(j));
  }
  close_to(-1);
  out += "MOTION\nFrames: " + std::to_string(bvh.frames.rows()) + "\nFrame Time: " +
         text::format_double(bvh.frame_time) + "\n";
  for (long f = 0; f < bvh.frames.rows(); ++f) {
    for (long c = 0; c < bvh.frames.cols(); ++c) {
      if (c) out += ' ';
      out += text::format_double(bvh.frames(f, c));
    }
    out += '\n';
  }
  return out;
}

void write_bvh(const std::filesystem::path& file, const Bvh& bvh) {
  text::write_file(file, format_bvh(bvh), "BVH motion");
}

Eigen::MatrixXd bvh_positions(const Bvh& bvh) {
  const long N = static_cast<long>(bvh.joints.size());
  if (bvh.frames.cols() != bvh.channel_count())
    throw Error("bvh_positions: frames have " + std::to_string(bvh.frames.cols()) + " columns, the hierarchy has " +
                std::to_string(bvh.channel_count()) + " channels");
  Eigen::MatrixXd out(bvh.frames.rows(), 3 * N);
  std::vector<Eigen::Matrix3d> R(N);
  std::vector<Eigen::Vector3d> P(N);
  for (long f = 0; f < bvh.frames.rows(); ++f) {
    for (long j = 0; j < N; ++j) {
      const BvhJoint& joint = bvh.joints[j];
      Eigen::Matrix3d local = Eigen::Matrix3d::Identity();
      Eigen::Vector3d translation = joint.offset;
      for (size_t c = 0; c < joint.channels.size(); ++c) {
        const double v = bvh.frames(f, joint.first_channel + static_cast<long>(c));
        switch (joint.channels[c]) {
          case BvhChannel::Xposition: translation.x() += v; break;
          case BvhChannel::Yposition: translation.y() += v; break;
          case BvhChannel::Zposition: translation.z() += v; break;
          default: local = local * channel_rotation(joint.channels[c], v);
        }
      }
      if (joint.parent < 0) {
        P[j] = translation;
        R[j] = local;
      } else {
        P[j] = P[joint.parent] + R[joint.parent] * translation;
        R[j] = R[joint.parent] * local;
      }
      out.block<1, 3>(f, 3 * j) = P[j].transpose();
    }
  }
  return out;
}

Bvh motion_to_bvh(const Skeleton& skeleton, const Motion& motion, double scale) {
  if (!(scale > 0) || !std::isfinite(scale)) throw Error("motion_to_bvh: scale must be > 0, got " + text::format_double(scale));
  const ForwardKinematics fk(skeleton);
  if (motion.channels.cols() != fk.channel_count())
    throw Error("motion_to_bvh: motion has " + std::to_string(motion.channels.cols()) + " channels, skeleton '" +
                skeleton.name + "' has " + std::to_string(fk.channel_count()));
  if (!(motion.frames_per_second > 0))
    throw Error("motion_to_bvh: frames_per_second must be > 0, got " + text::format_double(motion.frames_per_second));
  Bvh bvh;
  bvh.frame_time = 1.0 / motion.frames_per_second;
  const std::vector<BvhChannel> rotation{BvhChannel::Zrotation, BvhChannel::Yrotation, BvhChannel::Xrotation};
  BvhJoint root;
  root.name = "root";
  root.channels = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition};
  root.channels.insert(root.channels.end(), rotation.begin(), rotation.end());
  bvh.joints.push_back(root);
  std::vector<int> bone_joint(skeleton.bones.size(), -1);
  int channel = 6;
  // Depth-first from the root so the file's nesting matches the joint order.
  std::vector<std::pair<int, int>> stack;  // (bone, parent joint)
  for (auto it = skeleton.root_children.rbegin(); it != skeleton.root_children.rend(); ++it) stack.push_back({*it, 0});
  while (!stack.empty()) {
    const auto [b, parent_joint] = stack.back();
    stack.pop_back();
    const Bone& bone = skeleton.bones[b];
    BvhJoint j;
    j.name = bone.name;
    j.parent = parent_joint;
    j.offset = bone.parent < 0 ? Eigen::Vector3d::Zero()
                               : Eigen::Vector3d(skeleton.bones[bone.parent].direction *
                                                 skeleton.bones[bone.parent].length * scale);
    j.channels = rotation;
    j.first_channel = channel;
    channel += 3;
    const int index = static_cast<int>(bvh.joints.size());
    bone_joint[b] = index;
    bvh.joints.push_back(j);
    if (bone.children.empty()) {
      BvhJoint end;
      end.name = bone.name + "/End Site";
      end.parent = index;
      end.end_site = true;
      end.offset = bone.direction * bone.length * scale;
      end.first_channel = channel;
      bvh.joints.push_back(end);
    }
    for (auto it = bone.children.rbegin(); it != bone.children.rend(); ++it) stack.push_back({*it, index});
  }
  const long T = motion.frame_count();
  bvh.frames.resize(T, channel);
  auto zyx_degrees = [](const Eigen::Matrix3d& R) {
    // R = Rz(z) Ry(y) Rx(x) = euler_matrix("XYZ", (x, y, z)); channels are written Z Y X.
    const Eigen::Vector3d a = euler_angles(R, "XYZ") / kDeg;
    return Eigen::Vector3d(a[2], a[1], a[0]);
  };
  for (long t = 0; t < T; ++t) {
    const Eigen::VectorXd x = motion.channels.row(t).transpose();
    const Pose p = fk.pose(x);
    bvh.frames.block<1, 3>(t, 0) = (p.root_position * scale).transpose();
    bvh.frames.block<1, 3>(t, 3) = zyx_degrees(p.root_rotation).transpose();
    for (size_t b = 0; b < skeleton.bones.size(); ++b)
      bvh.frames.block<1, 3>(t, bvh.joints[bone_joint[b]].first_channel) =
          zyx_degrees(fk.local_rotation(static_cast<int>(b), x)).transpose();
  }
  return bvh;
}

}  // namespace tclvm::mocap
