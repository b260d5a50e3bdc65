#include "crossval/report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>

#include "common/csv.h"
#include "util/error.h"
#include "util/safe_file.h"

namespace fs = std::filesystem;

namespace tclvm::crossval {

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? NAN : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Each method's (leg, body, nn leg, nn body) per trial of one activity ("" = all), the
// methods in the order they first appear.
struct ByMethod {
  std::map<std::string, std::vector<std::array<double, 4>>> errors;
  std::vector<std::string> order;
};
ByMethod by_method(const std::vector<std::vector<std::string>>& rows, const std::string& activity) {
  std::map<std::string, double> nn_leg, nn_body;
  for (const auto& r : rows)
    if (r[4] == "nn") nn_leg[r[1]] = std::stod(r[10]), nn_body[r[1]] = std::stod(r[11]);
  ByMethod by;
  for (const auto& r : rows) {
    if (!activity.empty() && r[2] != activity) continue;
    const std::string m = r[4] == "nn" ? "nearest neighbour" : r[4] == "gplvm" ? "GP-LVM " + r[8] : r[4];
    if (!by.errors.count(m)) by.order.push_back(m);
    by.errors[m].push_back({std::stod(r[10]), std::stod(r[11]), nn_leg[r[1]], nn_body[r[1]]});
  }
  return by;
}

// Mean, median and wins against nearest neighbour of one method's errors: a printed line
// (the method's name padded to `width`) and a summary row.
std::vector<std::string> summarise_method(const std::string& label, const std::string& m, int width,
                                          const std::vector<std::array<double, 4>>& v) {
  std::vector<double> leg, body;
  double sl = 0, sb = 0, snl = 0, snb = 0;
  int wl = 0, wb = 0, both = 0;
  for (const auto& e : v) {
    leg.push_back(e[0]), body.push_back(e[1]);
    sl += e[0], sb += e[1], snl += e[2], snb += e[3];
    wl += e[0] < e[2], wb += e[1] < e[3], both += e[0] < e[2] && e[1] < e[3];
  }
  const double n = static_cast<double>(v.size());
  const bool nn = m == "nearest neighbour";
  std::printf("%-6s %-*s %3zu  mean %5.2f / %5.2f  median %5.2f / %5.2f", label.c_str(), width, m.c_str(), v.size(),
              sl / n, sb / n, median(leg), median(body));
  if (!nn)
    std::printf("  vs NN: mean %+5.1f%% / %+5.1f%%, wins %d / %d, both %d of %zu", 100 * (sl / snl - 1),
                100 * (sb / snb - 1), wl, wb, both, v.size());
  std::printf("\n");
  using experiments::csv_number;
  return {label, m, std::to_string(v.size()), csv_number(sl / n), csv_number(sb / n), csv_number(median(leg)),
          csv_number(median(body)), nn ? "" : std::to_string(wl), nn ? "" : std::to_string(wb),
          nn ? "" : std::to_string(both)};
}

}  // namespace

namespace {
// The chosen trials' files (file_of(k)) joined under `header` into out/name, written whole.
void join_trial_files(const Plan& plan, const std::vector<std::string>& header,
                      const std::function<fs::path(std::size_t)>& file_of, const std::string& name) {
  std::string text = experiments::csv_line(header) + "\n";
  for (std::size_t k : plan.chosen) {
    std::ifstream in(file_of(k));
    std::string line;
    if (!in || !std::getline(in, line)) continue;  // a trial that failed has no file
    while (std::getline(in, line)) text += line + "\n";
  }
  write_file_atomically((plan.out / name).string(), text, "result file");
}
}  // namespace

std::vector<std::vector<std::string>> merge_trials(const Plan& plan) {
  join_trial_files(plan, kHeader, [&](std::size_t k) { return plan.trial_file(k); }, "crossval.csv");
  join_trial_files(plan, kJointHeader, [&](std::size_t k) { return plan.joints_file(k); }, "crossval_joints.csv");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t k : plan.chosen)
    if (fs::exists(plan.trial_file(k)))
      for (auto& r : read_rows(plan.trial_file(k))) rows.push_back(std::move(r));
  return rows;
}

void write_summary(const std::vector<std::vector<std::string>>& rows, const fs::path& out) {
  std::printf("\n(RMS degrees, leg / body; last third of each held-out trial removed)\n");
  const ByMethod all = by_method(rows, "");
  int width = 22;  // the methods' column fits the longest label (authors-a-w-d-v, ...)
  for (const auto& m : all.order) width = std::max(width, static_cast<int>(m.size()));
  std::vector<std::vector<std::string>> summary;
  for (const std::string activity : {"", "walk", "run"}) {
    const ByMethod by = activity.empty() ? all : by_method(rows, activity);  // all trials: grouped above
    const std::string label = activity.empty() ? "all" : activity + "s";
    for (const auto& m : by.order) summary.push_back(summarise_method(label, m, width, by.errors.at(m)));
  }
  experiments::write_csv(out / "crossval_summary.csv",
                         {"trials", "method", "n", "mean_leg", "mean_body", "median_leg", "median_body", "wins_leg",
                          "wins_body", "wins_both"},
                         summary);
  std::cout << "wrote " << (out / "crossval.csv").string() << ", " << (out / "crossval_summary.csv").string()
            << " and " << (out / "crossval_joints.csv").string() << " (each removed column's error)\n";
}

}  // namespace tclvm::crossval
