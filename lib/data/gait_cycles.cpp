#include "data/gait_cycles.h"

#include <algorithm>
#include <cmath>

#include "data/gait_analysis.h"
#include "mocap/pose59.h"
#include "util/error.h"

namespace tclvm::data {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

GaitCycleSet gait_cycles(const Dataset& dataset, int cycles) {
  if (dataset.trials.empty()) throw Error("gait cycles: the data set has no trials");
  GaitCycleSet out;
  std::vector<Eigen::MatrixXd> blocks;
  long total = 0;
  for (std::size_t i = 0; i < dataset.trials.size(); ++i) {
    const Trial& t = dataset.trials[i];
    TrialGait g;
    if (!t.phase.empty()) {
      g.phase = t.phase;
      g.right_contacts = t.right_contacts;
      g.left_contacts = t.left_contacts;
    } else {
      if (!dataset.skeleton) throw Error("gait cycles: trial " + t.name + " needs the data set's skeleton");
      g = trial_gait(t, *dataset.skeleton);
    }
    long first = 0, last = t.frame_count() - 1;
    if (cycles > 0) {
      // Cycles from the right heel strike, or from the left one when a short trial (a CMU
      // run holds about one cycle) has fewer than two right strikes.
      const auto& rc = g.right_contacts.size() >= 2 ? g.right_contacts : g.left_contacts;
      if (rc.size() < 2)
        throw Error("gait cycles: trial " + t.name + " has " + std::to_string(g.right_contacts.size()) +
                    " right and " + std::to_string(g.left_contacts.size()) +
                    " left heel strikes, a complete cycle needs 2 of one foot");
      first = rc[0];
      last = rc[std::min<std::size_t>(rc.size() - 1, static_cast<std::size_t>(cycles))];
    }
    const long n = last - first + 1;
    blocks.push_back(t.Y.middleRows(first, n));
    out.names.push_back(t.name);
    out.activities.push_back(t.activity);
    out.lengths.push_back(n);
    out.first_rows.push_back(first);
    for (long r = first; r <= last; ++r) out.trial_of_row.push_back(static_cast<long>(i));
    const auto add = [&](const std::vector<long>& contacts, std::vector<long>& to) {
      for (long c : contacts)
        if (c >= first && c <= last) to.push_back(total + c - first);
    };
    add(g.right_contacts, out.right_contacts);
    add(g.left_contacts, out.left_contacts);
    out.phase.conservativeResize(total + n);
    for (long r = 0; r < n; ++r) out.phase[total + r] = g.phase.at(first + r);
    // The phase wraps at 2 pi; each step's advance is taken modulo 2 pi (a step never covers
    // a whole cycle: a run's is about a twentieth of one at 30 frames/s).
    double advance = 0;
    for (long r = 1; r < n; ++r) {
      const double d = out.phase[total + r] - out.phase[total + r - 1];
      advance += d - 2 * kPi * std::floor(d / (2 * kPi));
    }
    out.cycle_rate.conservativeResize(total + n);
    out.cycle_rate.segment(total, n).setConstant(advance / (2 * kPi * static_cast<double>(std::max(1L, n - 1))));
    const auto steps = t.Y.block(first, mocap::kPose59StepX, n, 2);  // dTX, dTZ side by side
    out.step_length.conservativeResize(total + n);
    out.step_length.segment(total, n).setConstant(steps.rowwise().norm().mean());
    total += n;
  }
  out.Y.resize(total, blocks.front().cols());
  long at = 0;
  for (const auto& b : blocks) {
    out.Y.middleRows(at, b.rows()) = b;
    at += b.rows();
  }
  return out;
}

}  // namespace tclvm::data
