#include "crossval/trials.h"

#include <algorithm>
#include <fstream>
#include <iostream>

#include "common/driver.h"
#include "data/cmu35.h"
#include "data/training_set.h"
#include "util/error.h"
#include "util/safe_file.h"

namespace fs = std::filesystem;

namespace tclvm::crossval {

const std::vector<std::string> kHeader = {"data", "test_sequence", "activity", "missing_from", "method",
                                          "latent_dim", "inducing", "iterations", "reconstruction", "dynamics",
                                          "leg_rms_deg", "body_rms_deg", "train_seconds",
                                          "dynamics_fit", "reconstruction_iterations"};

const std::vector<std::string> kJointHeader = {"data", "test_sequence", "activity", "method", "reconstruction",
                                               "set", "column", "rms_deg"};

fs::path Plan::trial_file(std::size_t k) const { return out / "trials" / (all.trials[k].name + ".csv"); }
fs::path Plan::joints_file(std::size_t k) const { return out / "trials" / (all.trials[k].name + ".joints.csv"); }

namespace {

// --trials as indices into the data's `count` trials; `numbers` is how --trials names each.
std::vector<std::size_t> choose(const std::string& text, const std::vector<int>& numbers, std::size_t count) {
  std::vector<std::size_t> chosen;
  if (text == "all") {
    for (std::size_t k = 0; k < count; ++k) chosen.push_back(k);
    return chosen;
  }
  for (int n : experiments::parse_int_list("trials", text, 1, 1000)) {
    const auto it = std::find(numbers.begin(), numbers.end(), n);
    if (it == numbers.end()) throw Error("--trials: the data has no trial " + std::to_string(n));
    const auto k = static_cast<std::size_t>(it - numbers.begin());
    // Held out twice, a trial would be counted twice in the summary.
    if (std::find(chosen.begin(), chosen.end(), k) != chosen.end())
      throw Error("--trials " + text + ": trial " + std::to_string(n) + " is named twice");
    chosen.push_back(k);
  }
  return chosen;
}

}  // namespace

Plan plan_trials(const Flags& f) {
  data::TrainingSetOptions every_trial;
  every_trial.cmu_trials = data::cmu35_trials();
  data::TrainingSet set = data::load_training_set(f.data, every_trial);
  Plan plan{std::move(set.data), set.source, {}, f.out_dir};
  std::vector<int> numbers = every_trial.cmu_trials;  // CMU: 35_NN
  if (!set.cmu_dir) {
    numbers.clear();  // generated: the 1-based index
    for (std::size_t k = 0; k < plan.all.trials.size(); ++k) numbers.push_back(static_cast<int>(k + 1));
    std::cout << "no --data and no TCLVM_DATA: using the embedded generated gait\n";
  }
  plan.chosen = choose(f.trials, numbers, plan.all.trials.size());
  create_output_folder(plan.out.string(), "--out");
  fs::create_directories(plan.out / "trials");
  const experiments::GplvmOptions& g = f.gplvm;
  std::cout << "data: " << plan.source << ", " << plan.all.trials.size() << " trials; holding out "
            << plan.chosen.size() << "; q = " << g.latent_dim << ", M = " << g.inducing << ", " << g.iterations
            << " iterations, " << f.jobs << " job(s)\n";
  return plan;
}

std::vector<std::size_t> trials_to_run(const Plan& plan, const Flags& f) {
  const experiments::GplvmOptions& g = f.gplvm;
  std::vector<std::size_t> todo;
  for (std::size_t k : plan.chosen) {
    const fs::path file = plan.trial_file(k);
    if (!fs::exists(file) || !fs::exists(plan.joints_file(k))) {
      todo.push_back(k);
      continue;
    }
    const auto rows = read_rows(file);
    // The authors' rows' label says which starts and weights made them (gplvm_method.cpp).
    const std::string authors_label = "authors" + variant_suffix(g);
    const auto has = [&](const std::string& label) {
      return std::any_of(rows.begin(), rows.end(), [&](const auto& r) { return r.size() > 8 && r[8] == label; });
    };
    if (rows.empty() || rows[0].size() != kHeader.size() || rows[0][0] != plan.source ||
        rows[0][5] != std::to_string(g.latent_dim) || rows[0][6] != std::to_string(g.inducing) ||
        rows[0][7] != std::to_string(g.iterations) || rows[0][13] != std::to_string(g.dynamics_fit) ||
        rows[0][14] != std::to_string(g.reconstruction_iterations) ||
        has("oracle-latent") != g.oracle_latent || !has(authors_label))
      throw Error(file.string() + " was made from other data or settings: choose another --out");
  }
  std::cout << plan.chosen.size() - todo.size() << " trial(s) already done, " << todo.size() << " to run\n"
            << std::flush;
  return todo;
}

std::vector<std::vector<std::string>> read_rows(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f(1);
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) f.emplace_back();
      else f.back() += c;
    }
    rows.push_back(f);
  }
  return rows;
}

}  // namespace tclvm::crossval
