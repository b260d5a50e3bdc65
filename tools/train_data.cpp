// The training trials of tclvm train's --data (train_data.h).
#include "train_data.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "data/cmu35.h"
#include "data/data_source.h"
#include "data/training_set.h"
#include "mocap/bvh.h"
#include "mocap/bvh_pose.h"
#include "mocap/motion.h"
#include "mocap/pose59.h"
#include "mocap/skeleton.h"
#include "motion_input.h"
#include "util/error.h"

namespace tclvm::cli {

namespace {
// AMC files given to --data, each a trial (against --asf or the skeleton its header names).
data::Dataset load_amc_files(const std::vector<std::string>& files, const std::string& asf, bool keep_channels) {
  data::Dataset d;
  for (const auto& f : files) {
    if (extension_of(f) != ".amc")
      throw Error("--data " + f + ": expected a CMU-35 folder, .amc files or .bvh files (got '" + extension_of(f) + "')");
    const mocap::Skeleton sk = mocap::read_asf(skeleton_for_amc(f, asf));
    mocap::check_pose59_layout(sk);
    const mocap::Motion m = mocap::read_amc(f, sk);
    if (m.frame_count() < 2) throw Error(f + ": a trial needs at least 2 frames for the pose vector");
    data::Trial t;
    t.name = std::filesystem::path(f).stem().string();
    t.activity = "unknown";
    t.Y = mocap::channels_to_pose59(m.channels);
    if (keep_channels) t.motion = m;
    d.trials.push_back(std::move(t));
  }
  return d;
}

// BVH files given to --data, each a trial named bvh_NN by its place in the list (so that
// --activities "walk:1-2 run:3" labels them), all with one set of joints and channels (the
// offsets may differ, as two people's do); the pose vector is mocap/bvh_pose.h's.
data::Dataset load_bvh_files(const std::vector<std::string>& files, const std::string& asf) {
  if (!asf.empty()) throw Error("--asf is for AMC files; a BVH file holds its own hierarchy");
  data::Dataset d;
  std::vector<std::string> layout;  // "joint.channel" of the first file
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (extension_of(files[i]) != ".bvh")
      throw Error("--data " + files[i] + ": expected .bvh files, as the others (got '" + extension_of(files[i]) + "')");
    const mocap::Bvh b = mocap::read_bvh(files[i]);
    const std::vector<std::string> channels = b.channel_names();
    if (i == 0) {
      layout = channels;
      d.bvh_hierarchy = mocap::bvh_hierarchy_text(b);
    } else if (channels != layout) {
      throw Error("--data " + files[i] + ": its joints and channels are not those of " + files[0] + " (" +
                  std::to_string(channels.size()) + " against " + std::to_string(layout.size()) +
                  " channels); every BVH file of a model has one hierarchy");
    }
    data::Trial t;
    char name[32];
    std::snprintf(name, sizeof name, "bvh_%02zu", i + 1);
    t.name = name;
    t.activity = "unknown";
    t.Y = mocap::bvh_to_pose(b, files[i]);
    d.trials.push_back(std::move(t));
  }
  return d;
}

double file_bytes(const std::filesystem::path& f) {
  std::error_code ec;  // an unreadable file is reported by its reader, not here
  const auto n = std::filesystem::file_size(f, ec);
  return ec ? 0.0 : static_cast<double>(n);
}
}  // namespace

data::Dataset load_training_data(const std::vector<std::string>& data, const std::string& asf, std::string& source,
                                 TrainRanks* ranks, bool keep_channels) {
  data::Dataset ds;
  const bool files = data.size() > 1 || (data.size() == 1 && (extension_of(data[0]) == ".amc" ||
                                                               extension_of(data[0]) == ".bvh"));
  if (files) {
    const auto given = [&](const char* ext) {
      return std::count_if(data.begin(), data.end(), [&](const std::string& f) { return extension_of(f) == ext; });
    };
    const bool bvh = given(".bvh") > 0;
    if (bvh && given(".amc") > 0) throw Error("--data: give AMC files or BVH files, not both");
    // Each rank would check only its own files' hierarchy against each other's.
    if (bvh && ranks) throw Error("--data: BVH files train in one process (over MPI ranks, give AMC files or a folder)");
    std::vector<std::string> mine = data;
    if (ranks) {
      std::vector<double> weights;
      for (const auto& f : data) weights.push_back(file_bytes(f));
      const auto [first, last] = ranks->my_trials(weights);
      mine.assign(data.begin() + first, data.begin() + last);
    }
    if (bvh) {
      if (keep_channels) throw Error("--pose-frame heading is for the CMU pose vector; BVH poses stay in the world frame");
      ds = load_bvh_files(mine, asf);
      source = std::to_string(data.size()) + " BVH file(s) (trials bvh_01.. in the order given)";
    } else {
      ds = load_amc_files(mine, asf, keep_channels);
      source = std::to_string(data.size()) + " AMC file(s)";
    }
  } else {
    const std::string flag = data.empty() ? "" : data[0];
    data::TrainingSetOptions o;
    o.cmu_label = "CMU subject 35 training trials";
    o.keep_channels = keep_channels;
    const auto dir = ranks ? data::resolve_cmu35_dir(data.empty() ? std::nullopt : std::optional<std::string>(flag))
                           : std::nullopt;
    if (dir) {
      std::vector<double> weights;
      for (const int t : o.cmu_trials) weights.push_back(file_bytes(data::cmu35_trial_path(*dir, t)));
      const auto [first, last] = ranks->my_trials(weights);
      o.cmu_trials.assign(o.cmu_trials.begin() + first, o.cmu_trials.begin() + last);
    }
    data::TrainingSet ts = data::load_training_set(flag, o);
    ds = std::move(ts.data);
    source = ts.source;
    if (ranks && !ts.cmu_dir) {  // the generated gait: every rank makes it, each keeps its block
      std::vector<double> weights;
      for (const auto& t : ds.trials) weights.push_back(static_cast<double>(t.frame_count()));
      const auto [first, last] = ranks->my_trials(weights);
      ds.trials = std::vector<data::Trial>(ds.trials.begin() + first, ds.trials.begin() + last);
    }
  }
  return ds;
}

}  // namespace tclvm::cli
