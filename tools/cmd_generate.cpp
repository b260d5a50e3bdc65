// tclvm generate --out DIR: the embedded generated gait as ASF/AMC files in the CMU layout
// (a skeleton file per subject and 30fps/<trial>.amc), with its ground truth (phase, heel
// strikes) and each trial's gait parameters and each subject's body.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

#include "commands.h"
#include "flag_checks.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "mocap/text.h"
#include "motion_input.h"
#include "synth/gait.h"
#include "util/error.h"
#include "util/safe_file.h"

namespace fs = std::filesystem;
namespace po = boost::program_options;

namespace tclvm::cli {

namespace {

// Like every file tclvm writes: a failed write (disk full) names the file and leaves no
// partial file behind (util/safe_file.h).
void write_text(const fs::path& file, const std::string& text) {
  write_file_atomically(file.string(), text, "generated file");
}

std::string frames_list(const std::vector<long>& frames) {  // 1-based, space separated
  std::string s;
  for (long f : frames) {
    if (!s.empty()) s += ' ';
    s += std::to_string(f + 1);
  }
  return s;
}

}  // namespace

int run_generate(const Args& args) {
  po::options_description opts("tclvm generate --out DIR: write the generated gait (walks and runs) as ASF/AMC files");
  std::string out, layout = "gen";
  synth::GaitOptions o;
  long long seed = o.seed;  // signed, so that -1 is refused rather than wrapped to 4294967295
  opts.add_options()("help,h", "this help")
      ("out,o", po::value(&out), "folder to write (created), required")
      ("layout", po::value(&layout)->default_value("gen"),
       "gen: gen.asf + 30fps/gen_NN.amc; cmu35: a stand-in with CMU subject 35's layout and trial numbers "
       "(35.asf + 30fps/35_NN.amc, walks 01-16 and 28-34, runs 17-26, 35_29 a 125-frame walk), so every "
       "command that takes a CMU-35 folder runs on it")
      ("seed", po::value(&seed)->default_value(seed), "random seed (subjects, speeds, turns, styles)")
      ("subjects", po::value(&o.subjects)->default_value(o.subjects),
       "generated subjects (1..20), each with its own body proportions, style and skeleton; with more than one "
       "(gen layout) subject K's skeleton is gen_sK.asf and its trials 30fps/gen_sK_NN.amc")
      ("straight", po::bool_switch(), "no turning trials (by default about half the trials turn)")
      ("walks", po::value(&o.walk_trials)->default_value(o.walk_trials), "walks per subject (gen layout)")
      ("runs", po::value(&o.run_trials)->default_value(o.run_trials), "runs per subject (gen layout)")
      ("noise", po::value(&o.noise_degrees)->default_value(o.noise_degrees), "jitter on every angle, degrees (0..5)")
      ("fps", po::value(&o.frames_per_second)->default_value(o.frames_per_second), "frame rate (10..240)");
  const auto vm = parse_options_or_help(args, opts);
  if (!vm) return 0;  // --help
  if (out.empty()) throw Error("--out is required (the folder to write)");
  if (layout != "gen" && layout != "cmu35") throw Error("--layout '" + layout + "': accepted gen, cmu35");
  o.turning = !(*vm)["straight"].as<bool>();
  // Each flag's range named by the flag (generate_gait's own checks name its fields).
  o.seed = seed_from_flag(seed);
  check_flag_range("subjects", o.subjects, 1, 20);
  check_flag_range("walks", o.walk_trials, 0, 99);
  check_flag_range("runs", o.run_trials, 0, 99);
  if (o.walk_trials + o.run_trials == 0) throw Error("--walks 0 --runs 0: at least one trial is needed");
  if (!(o.noise_degrees >= 0 && o.noise_degrees <= 5)) throw Error("--noise " + mocap::text::format_double(o.noise_degrees) + ": must be in [0, 5] degrees");
  if (!(o.frames_per_second >= 10 && o.frames_per_second <= 240))
    throw Error("--fps " + mocap::text::format_double(o.frames_per_second) + ": must be in [10, 240]");
  // CMU-35 trial numbers: walks 01-16, 28-34 (the last generated walk, 125 frames, is
  // 29, the protocol's test trial), runs 17-26.
  std::vector<int> numbers;
  // The trials' folder names their rate (amc_frame_rate reads it back): CMU's layout is 30fps/.
  const std::string rate_dir = mocap::text::format_double(o.frames_per_second) + "fps";
  if (layout == "cmu35" && o.frames_per_second != 30)
    throw Error("--layout cmu35 --fps " + mocap::text::format_double(o.frames_per_second) +
                ": CMU's layout holds its trials at 30 fps in 30fps/ (the data loaders read them as 30 fps); "
                "--layout gen takes other rates");
  if (layout == "cmu35") {
    if ((*vm)["walks"].defaulted() == false || (*vm)["runs"].defaulted() == false)
      throw Error("--walks/--runs apply to --layout gen; --layout cmu35 has CMU's 23 walks and 10 runs");
    if (o.subjects != 1) throw Error("--subjects applies to --layout gen; --layout cmu35 is one subject");
    o.walk_trials = 23;
    o.run_trials = 10;
    numbers = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 28, 30, 31, 32, 33, 34, 29};
    for (int n = 17; n <= 26; ++n) numbers.push_back(n);
  }
  synth::GeneratedGait g = synth::generate_gait(o);
  const fs::path dir(out);
  create_output_folder(out, "--out");
  fs::create_directories(dir / rate_dir);
  fs::create_directories(dir / "ground_truth");
  const bool several = g.subjects.size() > 1;
  auto asf_name = [&](size_t k) {
    return layout == "cmu35" ? std::string("35.asf") : several ? "gen_" + g.subjects[k].subject.name + ".asf" : "gen.asf";
  };
  std::string subjects_csv = "subject,asf,stature_m,leg_m,preferred_walk_speed_mps,arm_swing_gain,lean_deg,step_width_m\n";
  for (size_t k = 0; k < g.subjects.size(); ++k) {
    auto& s = g.subjects[k];
    s.skeleton.source = dir / asf_name(k);
    write_text(dir / asf_name(k), mocap::format_asf(s.skeleton));
    const auto length = [&](const char* bone) { return s.skeleton.bones[s.skeleton.find_bone(bone)].length * synth::kMetresPerUnit; };
    char row[256];
    std::snprintf(row, sizeof row, "%s,%s,%.4f,%.4f,%.4f,%.4f,%.3f,%.4f\n", s.subject.name.c_str(), asf_name(k).c_str(),
                  s.subject.body.stature_metres, length("lfemur") + length("ltibia"), s.subject.style.preferred_walk_speed,
                  s.subject.style.arm_swing_gain, s.subject.style.lean, s.subject.style.step_width);
    subjects_csv += row;
  }
  std::string csv =
      "trial,subject,activity,frames,fps,speed_mps,stride_m,cadence_hz,duty_factor,turn_curvature_per_m,"
      "right_heel_strikes,left_heel_strikes\n";
  for (size_t n = 0; n < g.trials.size(); ++n) {
    const auto& t = g.trials[n];
    char name[32];
    if (layout == "cmu35") std::snprintf(name, sizeof name, "35_%02d", numbers[n]);
    else std::snprintf(name, sizeof name, "%s", t.name.c_str());
    mocap::write_amc(dir / rate_dir / (std::string(name) + ".amc"), t.motion, g.skeleton_of(t));
    char row[256];
    std::snprintf(row, sizeof row, "%s,%s,%s,%ld,%g,%.4f,%.4f,%.4f,%.4f,%.4f,", name, g.subjects[t.subject].subject.name.c_str(),
                  t.activity.c_str(), t.motion.frame_count(), t.motion.frames_per_second, t.speed_mps, t.stride_metres,
                  t.cadence_hz, t.duty_factor, t.turn_curvature);
    csv += row + frames_list(t.right_contacts) + "," + frames_list(t.left_contacts) + "\n";
    std::string truth = "frame,phase_rad,right_stance,left_stance\n";
    for (long k = 0; k < t.motion.frame_count(); ++k) {
      std::snprintf(row, sizeof row, "%ld,%.17g,%d,%d\n", k + 1, t.phase[k], int(t.right_stance[k]), int(t.left_stance[k]));
      truth += row;
    }
    write_text(dir / "ground_truth" / (std::string(name) + ".csv"), truth);
  }
  write_text(dir / "trials.csv", csv);
  write_text(dir / "subjects.csv", subjects_csv);
  write_text(dir / "README.txt",
             "Generated by `tclvm generate` (seed " + std::to_string(o.seed) + "): NOT motion capture.\n"
             "A synthetic gait on skeletons with the CMU subject-35 topology and generated proportions.\n"
             + (several ? std::string("gen_sK.asf: subject K's skeleton") : asf_name(0) + ": the skeleton") +
             "; " + rate_dir + "/*.amc: the trials at " + mocap::text::format_double(o.frames_per_second) + " fps;\n"
             "trials.csv: subject, activity, gait parameters (speed, stride, cadence, stance fraction, turn) and 1-based\n"
             "heel-strike frames per trial; subjects.csv: each subject's body and style;\n"
             "ground_truth/*.csv: per frame the gait phase (radians, 0 at right heel strike) and which feet are on the ground.\n");
  std::printf("wrote %s: %zu subject%s (%s%s) and %zu trials in %s/ (", dir.string().c_str(), g.subjects.size(),
              several ? "s" : "", asf_name(0).c_str(), several ? ", ..." : "", g.trials.size(), rate_dir.c_str());
  int walks = 0;
  for (const auto& t : g.trials) walks += t.activity == "walk";
  std::printf("%d walks, %zu runs), trials.csv, subjects.csv, ground_truth/\n", walks, g.trials.size() - walks);
  return 0;
}

}  // namespace tclvm::cli
