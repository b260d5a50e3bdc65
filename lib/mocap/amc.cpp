// Acclaim motion (AMC) reader and writer. Bones are mapped by name (a frame may list
// them in any order); every frame must give every bone with DOFs exactly once.
#include <iostream>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "mocap/motion.h"
#include "mocap/text.h"
#include "util/error.h"

namespace tclvm::mocap {

namespace {

using text::quote;

struct Slot {
  int offset = 0;   // first channel
  int count = 0;    // values on the line
  int index = 0;    // slot number (root = 0, then bones with DOFs in :bonedata order)
  const std::vector<std::string>* dofs = nullptr;
  bool lower_root = false;
};

class AmcParser {
 public:
  AmcParser(const std::string& content, const std::string& file, const Skeleton& skeleton, const AmcOptions& options)
      : file_(file), lines_(text::split_lines(content)), skeleton_(skeleton), options_(options),
        ends_with_line_ending_(!content.empty() && (content.back() == '\n' || content.back() == '\r')) {
    channels_ = skeleton.channel_count();
    Slot root;
    root.offset = 0;
    root.count = static_cast<int>(skeleton.root_order.size());
    root.index = 0;
    slots_["root"] = root;
    slot_names_.push_back("root");
    // Offsets summed as we go (Skeleton::channel_offset per bone is quadratic in bones).
    int offset = root.count;
    for (std::size_t b = 0; b < skeleton.bones.size(); ++b) {
      const Bone& bone = skeleton.bones[b];
      if (bone.dofs.empty()) continue;
      Slot s;
      s.offset = offset;
      offset += static_cast<int>(bone.dofs.size());
      s.count = static_cast<int>(bone.dofs.size());
      s.index = static_cast<int>(slot_names_.size());
      s.dofs = &bone.dofs;
      slots_[bone.name] = s;
      slot_names_.push_back(bone.name);
    }
  }

  Motion parse() {
    if (skeleton_.root_order.empty())
      throw Error("parse_amc " + file_ + ": the skeleton has no root channels (missing :root order)");
    bool any = false;
    for (const auto& line : lines_) {
      line_ = line.number;
      const auto t = text::tokens(line.content);
      if (t.empty() || t[0].front() == '#') continue;
      any = true;
      if (t[0].front() == ':') {
        header(t);
      } else if (t.size() == 1 && text::to_long(t[0])) {
        start_frame(*text::to_long(t[0]));
      } else {
        bone_line(t);
      }
    }
    line_ = lines_.empty() ? 1 : lines_.back().number;
    if (!any) fail("empty file: expected an AMC motion (:FULLY-SPECIFIED, :DEGREES, then numbered frames)");
    if (frame_numbers_.empty()) fail("no frames: expected a frame number (e.g. '1') followed by 'root ...' and one line per bone");
    finish_frame();
    Motion m;
    const long T = static_cast<long>(frame_numbers_.size());
    m.channels.resize(T, channels_);
    for (long r = 0; r < T; ++r)
      for (int c = 0; c < channels_; ++c) m.channels(r, c) = values_[static_cast<std::size_t>(r) * channels_ + c];
    for (std::size_t s = 0; s < absent_.size(); ++s) {
      if (!absent_[s]) continue;
      const Slot& slot = slots_.at(slot_names_[s]);
      m.channels.middleCols(slot.offset, slot.count).setConstant(std::numeric_limits<double>::quiet_NaN());
      m.absent_bones.push_back(slot_names_[s]);
    }
    m.frame_numbers = std::move(frame_numbers_);
    m.source = file_;
    // A cut inside the last number ("-24.3226" -> "-2") still parses: the missing line
    // ending is the only trace of it.
    if (!ends_with_line_ending_)
      m.warnings.push_back(file_ + ":" + std::to_string(line_) +
                           ": the file does not end with a line ending, so it may be truncated (the last "
                           "frame's last value may be cut short)");
    return m;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw ParseError(file_, line_, message); }

  void header(const std::vector<std::string_view>& t) {
    if (!frame_numbers_.empty()) fail("expected bone data or a frame number, got header keyword " + quote(t[0]) + " after the first frame");
    std::string k(t[0]);
    for (auto& c : k) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (t.size() != 1) fail("expected nothing after " + std::string(t[0]) + ", got " + quote(t[1]));
    if (k == ":FULLY-SPECIFIED") {
      fully_specified_ = true;
    } else if (k == ":DEGREES") {
      degrees_ = true;
    } else if (k == ":RADIANS") {
      fail("expected :DEGREES: AMC files in radians are not supported");
    } else {
      fail("unknown header keyword " + quote(t[0]) + ": expected :FULLY-SPECIFIED or :DEGREES");
    }
  }

  void start_frame(long number) {
    if (!fully_specified_) fail("missing :FULLY-SPECIFIED header: expected it before the first frame");
    if (!degrees_ && skeleton_.angles_in_degrees) fail("missing :DEGREES header: expected it before the first frame");
    // The channels keep the file's numbers in the skeleton's angle unit: a :DEGREES motion
    // on an 'angle rad' skeleton would be read as radians, 57 times too large.
    if (degrees_ && !skeleton_.angles_in_degrees)
      fail(":DEGREES motion on a skeleton whose :units say 'angle rad'" +
           (skeleton_.source.empty() ? std::string() : " (" + skeleton_.source.string() + ")") +
           ": the angles would be misread; use a skeleton in degrees or an AMC file in radians (no :DEGREES)");
    if (!frame_numbers_.empty()) {
      finish_frame();
      const long prev = frame_numbers_.back();
      if (number == prev)
        fail("duplicate frame number " + std::to_string(number) + " (already begun at line " + std::to_string(frame_line_) + ")");
      if (number < prev)
        fail("frame number " + std::to_string(number) + " after frame " + std::to_string(prev) +
             ": expected increasing frame numbers");
      // Frames are a time series: every reader (dynamics, speed, the frame rate) takes the
      // next frame as 1/fps later, so a gap would join the motion across it silently.
      if (number != prev + 1)
        fail("frame number " + std::to_string(number) + " after frame " + std::to_string(prev) + ": " +
             (number - 1 > prev + 1 ? "frames " + std::to_string(prev + 1) + "-" + std::to_string(number - 1) + " are"
                                    : "frame " + std::to_string(prev + 1) + " is") +
             " missing (expected consecutive frame numbers)");
    }
    frame_numbers_.push_back(number);
    frame_line_ = line_;
    seen_at_.assign(slot_names_.size(), 0);
    values_.resize(values_.size() + static_cast<std::size_t>(channels_), 0.0);
  }

  void finish_frame() {
    const std::string frame = "frame " + std::to_string(frame_numbers_.back()) + " (line " + std::to_string(frame_line_) + ")";
    if (options_.allow_absent_bones && seen_at_[0] != 0) {
      // The first frame decides which bones the trial lacks; every later frame lacks the same.
      if (frame_numbers_.size() == 1)
        for (std::size_t s = 0; s < slot_names_.size(); ++s) absent_.push_back(seen_at_[s] == 0);
      for (std::size_t s = 0; s < slot_names_.size(); ++s)
        if (absent_[s] && seen_at_[s] != 0) {
          line_ = seen_at_[s];
          fail("bone " + quote(slot_names_[s]) + " is in " + frame + " but not in the first frame: a bone is either in "
               "every frame or in none");
        }
    }
    std::string missing;
    int missing_count = 0;
    for (std::size_t s = 0; s < slot_names_.size(); ++s) {
      if (seen_at_[s] != 0 || (s < absent_.size() && absent_[s])) continue;
      ++missing_count;
      if (missing_count <= 8) missing += (missing.empty() ? "" : ", ") + slot_names_[s];
    }
    if (missing_count == 0) return;
    if (missing_count > 8) missing += ", ... (" + std::to_string(missing_count) + " in all)";
    if (seen_at_[0] == 0)
      fail(frame + " has no 'root' line: missing root" + (missing_count > 1 ? "; also missing " + missing.substr(6) : ""));
    fail("truncated " + frame + ": expected a line for every bone with DOFs, missing " + missing);
  }

  void bone_line(const std::vector<std::string_view>& t) {
    const std::string name(t[0]);
    if (frame_numbers_.empty()) {
      if (!text::to_double(name) && slots_.count(name) == 0)
        fail("expected a header keyword or a frame number, got " + quote(t[0]));
      fail("expected a frame number before the first bone line, got " + quote(t[0]));
    }
    const auto it = slots_.find(name);
    if (it == slots_.end() && t.size() == 1 && text::to_double(t[0]))
      fail("expected an integer frame number, got " + quote(t[0]));
    if (it == slots_.end()) {
      if (text::to_long(t[0])) fail("expected a frame number alone on its line, got " + quote(t[0]) + " followed by more values");
      if (bone_without_dofs(name)) fail("bone " + quote(t[0]) + " has no degrees of freedom in the skeleton, so it cannot have values in a frame");
      fail("unknown bone " + quote(t[0]) + " in frame " + std::to_string(frame_numbers_.back()) + ": expected root or a bone of " +
           (skeleton_.source.empty() ? std::string("the skeleton") : skeleton_.source.string()));
    }
    const Slot& slot = it->second;
    if (seen_at_[slot.index] != 0)
      fail("bone " + quote(t[0]) + " appears twice in frame " + std::to_string(frame_numbers_.back()) + " (first at line " +
           std::to_string(seen_at_[slot.index]) + ")");
    seen_at_[slot.index] = line_;
    const int given = static_cast<int>(t.size()) - 1;
    if (given != slot.count) {
      std::string dofs;
      if (slot.dofs) {
        for (const auto& d : *slot.dofs) dofs += " " + d;
      } else {
        for (const auto& r : skeleton_.root_order) dofs += " " + r;
      }
      fail("wrong number of values for " + quote(t[0]) + ": expected " + std::to_string(slot.count) + " (" + dofs.substr(1) +
           "), got " + std::to_string(given));
    }
    double* row = values_.data() + values_.size() - static_cast<std::size_t>(channels_);
    for (int i = 0; i < slot.count; ++i) {
      const auto v = text::to_double(t[i + 1]);
      if (!v) {
        const std::string dof = slot.dofs ? (*slot.dofs)[i] : skeleton_.root_order[i];
        fail("non-numeric value for " + name + "." + dof + ": expected a finite number, got " + quote(t[i + 1]));
      }
      row[slot.offset + i] = *v;
    }
  }

  bool bone_without_dofs(const std::string& name) const {
    for (const auto& b : skeleton_.bones)
      if (b.name == name) return true;  // only on the way to an error: linear is fine
    return false;
  }

  std::string file_;
  std::vector<text::Line> lines_;
  const Skeleton& skeleton_;
  AmcOptions options_;
  std::vector<bool> absent_;  // allow_absent_bones: per slot, not in the first frame
  bool ends_with_line_ending_;
  int channels_ = 0;
  std::unordered_map<std::string, Slot> slots_;
  std::vector<std::string> slot_names_;
  long line_ = 0;
  bool fully_specified_ = false, degrees_ = false;
  std::vector<long> frame_numbers_;
  long frame_line_ = 0;
  std::vector<long> seen_at_;
  std::vector<double> values_;  // row-major T x channels
};

}  // namespace

Motion parse_amc(const std::string& content, const std::string& file_name, const Skeleton& skeleton,
                 const AmcOptions& options) {
  return AmcParser(content, file_name, skeleton, options).parse();
}

Motion read_amc(const std::filesystem::path& file, const Skeleton& skeleton, const AmcOptions& options) {
  Motion m = parse_amc(text::read_file(file, "AMC motion"), file.string(), skeleton, options);
  m.source = file;
  for (const auto& w : m.warnings) std::cerr << "warning: " << w << "\n";
  return m;
}

std::string format_amc(const Motion& motion, const Skeleton& skeleton) {
  const long T = motion.channels.rows();
  if (motion.channels.cols() != skeleton.channel_count())
    throw Error("format_amc: motion has " + std::to_string(motion.channels.cols()) + " channels but skeleton " +
                quote(skeleton.name) + " has " + std::to_string(skeleton.channel_count()));
  if (!motion.frame_numbers.empty() && static_cast<long>(motion.frame_numbers.size()) != T)
    throw Error("format_amc: motion has " + std::to_string(T) + " frames but " + std::to_string(motion.frame_numbers.size()) +
                " frame numbers");
  std::ostringstream o;
  o << "#!OML:ASF " << (skeleton.source.empty() ? std::string("tclvm") : skeleton.source.filename().string()) << "\n";
  o << ":FULLY-SPECIFIED\n";
  o << ":DEGREES\n";
  for (long t = 0; t < T; ++t) {
    const long number = motion.frame_numbers.empty() ? t + 1 : motion.frame_numbers[t];
    if (t > 0 && !motion.frame_numbers.empty() && number <= motion.frame_numbers[t - 1])
      throw Error("format_amc: frame numbers must increase, got " + std::to_string(number) + " after " +
                  std::to_string(motion.frame_numbers[t - 1]));
    o << number << "\n";
    o << "root";
    int c = 0;
    for (std::size_t i = 0; i < skeleton.root_order.size(); ++i) o << " " << text::format_double(motion.channels(t, c++));
    o << "\n";
    for (const auto& bone : skeleton.bones) {
      if (bone.dofs.empty()) continue;
      o << bone.name;
      for (std::size_t i = 0; i < bone.dofs.size(); ++i) o << " " << text::format_double(motion.channels(t, c++));
      o << "\n";
    }
  }
  return o.str();
}

void write_amc(const std::filesystem::path& file, const Motion& motion, const Skeleton& skeleton) {
  text::write_file(file, format_amc(motion, skeleton), "AMC motion");
}

}  // namespace tclvm::mocap
