#include "missing_data/runs.h"

#include <cstdio>
#include <iostream>

#include "common/driver.h"
#include "common/gplvm_method.h"
#include "data/data_source.h"
#include "data/generated.h"
#include "util/error.h"

namespace tclvm::missing_data {

data::MissingDataProtocol load_protocol(const Flags& f, bool& paper_setting) {
  const std::optional<std::filesystem::path> cmu =
      data::resolve_cmu35_dir(f.data.empty() ? std::nullopt : std::optional<std::string>(f.data));
  data::MissingDataProtocol p;
  paper_setting = false;
  if (cmu) {
    data::MissingDataOptions o;
    o.test_trial = f.test_sequence;
    o.missing_from_frame = f.missing_from;
    p = data::cmu35_missing_data(*cmu, o);
    paper_setting = f.test_sequence == 29 && f.missing_from == 63;
  } else {
    if (f.test_sequence_given)
      throw Error("--test-sequence applies to CMU data only (the generated gait holds out its last walk); pass --data DIR");
    p = data::generated_missing_data({}, f.missing_from_given ? std::optional<long>(f.missing_from) : std::nullopt);
    std::cout << "no --data and no TCLVM_DATA: using the embedded generated gait (pass --data DIR for the CMU files)\n";
  }
  std::cout << "data: " << p.source << "\n"
            << "training: " << p.training.trials.size() << " trials, " << p.training.frame_count() << " x "
            << p.training.dim() << "; test: " << p.test.name << ", " << p.test.frame_count()
            << " frames; parts removed from frame " << p.missing_from + 1 << " (" << p.missing_rows() << " frames)\n";
  for (const auto& s : p.missing_sets) std::cout << "missing set " << s.name << ": " << s.description << "\n";
  std::cout << std::flush;
  return p;
}

namespace {
experiments::GplvmOptions gplvm_options(const Flags& f, int q, int k) {
  experiments::GplvmOptions o;
  o.latent_dim = q;
  o.inducing = f.inducing > 0 ? f.inducing : experiments::published_inducing(q);
  o.iterations = f.iterations;
  o.seed = f.seed + static_cast<unsigned>(k);
  o.device = f.device;
  o.authors = f.procedures.count(infer::Procedure::Authors) > 0;
  o.per_frame = f.procedures.count(infer::Procedure::PerFrame) > 0;
  o.sequence = f.procedures.count(infer::Procedure::Sequence) > 0;
  o.reconstruction_iterations = f.reconstruction_iterations;
  o.point_starts = f.point_starts;
  o.metric_weights = f.metric_weights;
  o.learn_scales = f.learn_scales;
  o.dynamics_starts = f.dynamics_starts;
  o.per_activity_inducing = f.per_activity_inducing;
  o.dynamics_choice = f.dynamics_choice;
  o.log = &std::cout;
  return o;
}
}  // namespace

Results run_methods(const data::MissingDataProtocol& p, const Flags& f, const std::filesystem::path& csv) {
  Results out;
  const auto record = [&](experiments::Reconstruction r) {
    Row row{std::move(r), {}};
    row.rms = experiments::score(p, row.r);
    append_row(csv, p, row);
    out.rows.push_back(std::move(row));
  };
  if (f.run_nn()) {
    out.nn = experiments::nearest_neighbour(p);
    record(*out.nn);
  }
  if (!f.run_gplvm()) return out;
  for (int q : f.latent_dims) {
    for (int k = 0; k < f.seeds; ++k) {
      const experiments::GplvmOptions o = gplvm_options(f, q, k);
      std::cout << "GP-LVM q=" << q << " M=" << o.inducing << " seed " << o.seed << ": training " << f.iterations
                << " iterations on " << p.training.frame_count() << " frames\n"
                << std::flush;
      auto rs = experiments::gplvm(p, o);
      for (const auto& r : rs) {
        record(r);
        std::printf("  %-9s reconstruction: leg %s, body %s (%.1f s)\n", r.reconstruction.c_str(),
                    fixed2(out.rows.back().rms[0]).c_str(), fixed2(out.rows.back().rms[1]).c_str(), r.reconstruct_seconds);
      }
      if (k == 0) out.first_seed[q] = std::move(rs);
    }
  }
  return out;
}

void write_plots(const data::MissingDataProtocol& p, const Results& results, const std::filesystem::path& out,
                 bool no_plots) {
  for (const auto& [q, rs] : results.first_seed) {
    std::vector<const experiments::Reconstruction*> ms;
    std::vector<std::string> labels;
    if (results.nn) ms.push_back(&*results.nn), labels.push_back("nn");
    for (const auto& r : rs) ms.push_back(&r), labels.push_back("gplvm_" + r.reconstruction);
    const auto traj = out / ("trajectories_q" + std::to_string(q) + ".csv");
    write_trajectories(traj, p, ms, labels);
    std::cout << "wrote " << traj.string() << "\n";
    if (!no_plots) {
      const auto png = out / ("trajectories_q" + std::to_string(q) + ".png");
      experiments::run_plot_script("plot_missing_data.py",
                                   {traj.string(), png.string(),
                                    p.source + ", test " + p.test.name + ", GP-LVM q=" + std::to_string(q)},
                                   png);
    }
  }
}

}  // namespace tclvm::missing_data
