#include "data/generated.h"

#include <optional>

#include "mocap/pose59.h"
#include "util/error.h"

namespace tclvm::data {

namespace {
std::vector<long> shift_contacts(const std::vector<long>& frames, long rows) {
  std::vector<long> out;
  for (long f : frames)
    if (f >= 1 && f - 1 < rows) out.push_back(f - 1);
  return out;
}

// The trials of `subject` (every trial when it is empty) on `skeleton`.
Dataset trials_of(const synth::GeneratedGait& gait, std::optional<int> subject, const mocap::Skeleton& skeleton) {
  mocap::check_pose59_layout(skeleton);
  Dataset d;
  d.skeleton = skeleton;
  for (const auto& g : gait.trials) {
    if (subject && g.subject != *subject) continue;
    if (g.activity != "walk" && g.activity != "run")
      throw Error("generated trial " + g.name + ": activity '" + g.activity + "', expected walk or run");
    Trial t;
    t.name = g.name;
    t.activity = g.activity;
    t.Y = mocap::channels_to_pose59(g.motion.channels);
    if (!g.phase.empty()) {
      if (static_cast<long>(g.phase.size()) != g.motion.frame_count())
        throw Error("generated trial " + g.name + ": " + std::to_string(g.phase.size()) + " phase values for " +
                    std::to_string(g.motion.frame_count()) + " frames");
      t.phase.assign(g.phase.begin() + 1, g.phase.end());
    }
    t.right_contacts = shift_contacts(g.right_contacts, t.Y.rows());
    t.left_contacts = shift_contacts(g.left_contacts, t.Y.rows());
    t.motion = g.motion;
    d.trials.push_back(std::move(t));
  }
  return d;
}

}  // namespace

Dataset dataset_from_gait(const synth::GeneratedGait& gait) { return trials_of(gait, std::nullopt, gait.skeleton); }

Dataset dataset_from_gait(const synth::GeneratedGait& gait, int subject) {
  if (subject < 0 || subject >= static_cast<int>(gait.subjects.size()))
    throw Error("generated gait: no subject " + std::to_string(subject) + " (0-based; there are " +
                std::to_string(gait.subjects.size()) + ")");
  return trials_of(gait, subject, gait.subjects[subject].skeleton);
}

int generated_test_index(const Dataset& d) {
  for (int i = static_cast<int>(d.trials.size()) - 1; i >= 0; --i)
    if (d.trials[i].activity == "walk") return i;
  throw Error("the generated data set has no walk to hold out as the test trial");
}

}  // namespace tclvm::data
