// The missing-data experiment of the paper (Table 1): remove the right leg or the upper
// body from the test trial from a given frame on, predict them with the nearest-neighbour
// baseline and/or the GP-LVM (the published configuration, reconstructed by the authors'
// sequence procedure, the per-frame one and the sequence variant), report RMS errors in
// degrees beside the published values, write every row to DIR/missing_data.csv (naming
// data, test trial and gap), and plot true and predicted trajectories of removed angles.
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "common/csv.h"
#include "common/gplvm_method.h"
#include "common/missing_data_methods.h"
#include "data/data_source.h"
#include "data/generated.h"
#include "data/missing_data_protocol.h"
#include "mocap/pose59.h"
#include "common/driver.h"
#include "util/error.h"

namespace po = boost::program_options;
using namespace tclvm;

namespace {

struct Published {
  const char* label;
  double leg, body;
};

// Table 1 of the paper (CMU-35, test 35_29, parts removed from frame 63).
std::optional<Published> published(const std::string& method, std::optional<int> q) {
  if (method == "nn") return Published{"nearest neighbour", 4.11, 3.20};
  if (method == "gplvm" && q == 3) return Published{"GP-LVM q=3", 3.40, 2.49};
  if (method == "gplvm" && q == 4) return Published{"GP-LVM q=4", 3.38, 2.72};
  if (method == "gplvm" && q == 5) return Published{"GP-LVM q=5", 4.25, 2.78};
  return std::nullopt;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string fixed2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// One printed and saved row.
struct Row {
  experiments::Reconstruction r;
  std::vector<double> rms;  // leg, body
};

const char* kHeader = "%-18s %3s %4s %-10s %-5s %5s %7s %7s   %-13s %9s\n";

void print_row(const Row& row, bool paper_setting) {
  const auto& r = row.r;
  const auto pub = published(r.method, r.latent_dim);
  std::printf(kHeader, r.method == "nn" ? "nearest neighbour" : "GP-LVM", r.latent_dim ? std::to_string(*r.latent_dim).c_str() : "-",
              r.inducing ? std::to_string(*r.inducing).c_str() : "-", r.reconstruction.empty() ? "-" : r.reconstruction.c_str(),
              r.dynamics.empty() ? "-" : r.dynamics.c_str(), r.seed ? std::to_string(*r.seed).c_str() : "-", fixed2(row.rms[0]).c_str(), fixed2(row.rms[1]).c_str(),
              (paper_setting && pub) ? (fixed2(pub->leg) + " / " + fixed2(pub->body)).c_str() : "",
              fixed2(r.train_seconds).c_str());
  std::fflush(stdout);
}

// Every row names its data, test trial and gap (1-based first removed frame), so rows of
// different runs cannot be mistaken for each other even when appended.
void append_row(const std::filesystem::path& csv, const data::MissingDataProtocol& p, const Row& row) {
  const auto& r = row.r;
  experiments::append_csv_row(
      csv, {"data", "test_sequence", "missing_from", "method", "latent_dim", "inducing", "reconstruction", "dynamics",
            "seed", "leg_rms_deg", "body_rms_deg", "train_seconds"},
      {p.source, p.test.name, std::to_string(p.missing_from + 1), r.method,
       r.latent_dim ? std::to_string(*r.latent_dim) : "", r.inducing ? std::to_string(*r.inducing) : "",
       r.reconstruction, r.dynamics, r.seed ? std::to_string(*r.seed) : "", experiments::csv_number(row.rms[0]),
       experiments::csv_number(row.rms[1]), experiments::csv_number(r.train_seconds)});
}

// Long-format trajectories for the plot script: one line per (set, column, test frame),
// true value and each method's prediction (raw units, radians for the angles; empty
// where the frame is complete).
void write_trajectories(const std::filesystem::path& file, const data::MissingDataProtocol& p,
                        const std::vector<const experiments::Reconstruction*>& methods,
                        const std::vector<std::string>& labels) {
  std::filesystem::create_directories(file.parent_path().empty() ? "." : file.parent_path());
  std::ofstream out(file);
  if (!out) throw Error(file.string() + ": cannot write");
  const auto names = mocap::pose59_column_names();
  out << "set,column,name,frame";
  out << ",true";
  for (const auto& l : labels) out << "," << l;
  out << "\n";
  out.precision(10);
  for (std::size_t s = 0; s < p.missing_sets.size(); ++s) {
    const auto& set = p.missing_sets[s];
    for (std::size_t j = 0; j < set.columns.size(); ++j) {
      const int c = set.columns[j];
      const std::string name = c < static_cast<int>(names.size()) ? names[c] : "col" + std::to_string(c + 1);
      for (long t = 0; t < p.test.Y.rows(); ++t) {
        out << set.name << "," << c + 1 << "," << name << "," << t + 1 << "," << p.test.Y(t, c);
        for (const auto* m : methods) {
          out << ",";
          if (t >= p.missing_from) out << m->predicted[s](t - p.missing_from, j);
        }
        out << "\n";
      }
    }
  }
  if (!out) throw Error(file.string() + ": write failed");
}

int run(int argc, char** argv) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::string method, out_dir, latent_dims = "3,4,5", reconstruction = "all", device;
  std::optional<std::string> data_dir;
  int test_sequence = 29, inducing = 0, seeds = 1, point_starts = 1;
  unsigned seed = 1;
  long missing_from = 63, iterations = 1000, recon_iterations = 200;
  bool no_plots = false, append = false;
  po::options_description opts(
      "missing_data: the missing-data experiment (Table 1 of the paper)\n"
      "usage: missing_data --method nn|gplvm|all [--latent-dims 3,4,5] [--inducing M] [--iterations K]\n"
      "                    [--reconstruction authors,per-frame,sequence|all] [--seed S] [--seeds N]\n"
      "                    [--device D] [--data DIR] [--test-sequence NN] [--missing-from FRAME]\n"
      "                    [--out DIR] [--append]\n"
      "options");
  opts.add_options()("help,h", "print this help")
      ("method", po::value<std::string>(&method)->required(), ("reconstruction method; accepted: " + join(experiments::accepted_methods())).c_str())
      ("latent-dims", po::value<std::string>(&latent_dims)->default_value("3,4,5"), "GP-LVM latent dimensions q (comma-separated)")
      ("inducing", po::value<int>(&inducing)->default_value(0), "inducing points M in the mapping and the dynamics "
                                                               "(0: the protocol's, 200 for q = 4, else 100)")
      ("iterations", po::value<long>(&iterations)->default_value(1000), "L-BFGS evaluations of training")
      ("reconstruction", po::value<std::string>(&reconstruction)->default_value("all"),
       "GP-LVM reconstructions, comma-separated: authors (the published procedure: the whole test sequence jointly, "
       "joint posterior covariance + dynamics) | per-frame (each frame alone) | sequence (per-frame likelihoods + "
       "per-step dynamics, from the per-frame solution) | all")
      ("reconstruction-iterations", po::value<long>(&recon_iterations)->default_value(200),
       "L-BFGS evaluations per frame (per-frame) or per trajectory (authors, sequence)")
      ("point-starts", po::value<int>(&point_starts)->default_value(1),
       "per-frame optimisation from the K best inducing points, best optimum kept (1: the best one only)")
      ("seed", po::value<unsigned>(&seed)->default_value(1), "seed of the MLP back-constraint's random hidden layer")
      ("seeds", po::value<int>(&seeds)->default_value(1), "train each q with seeds S, S+1, ..., S+N-1 and report mean and spread")
      ("device", po::value<std::string>(&device)->default_value(""), "cpu | opencl | opencl:PLATFORM:DEVICE (default $TCLVM_DEVICE, else cpu)")
      ("data", po::value<std::string>(), "CMU subject-35 folder (35.asf and 30fps/35_NN.amc, or a folder holding cmu35/); "
                                         "default $TCLVM_DATA, else the embedded generated gait")
      ("test-sequence", po::value<int>(&test_sequence)->default_value(29), "CMU test trial 35_NN (the others of the protocol's 31 train)")
      ("missing-from", po::value<long>(&missing_from)->default_value(63),
       "1-based frame of the test trial's 59-dim sequence from which the parts are removed")
      ("no-plots", po::bool_switch(&no_plots), "write the trajectory CSVs but do not run the plot script")
      ("out", po::value<std::string>(&out_dir)->default_value("./out"), "folder for missing_data.csv, trajectories and plots")
      ("append", po::bool_switch(&append), "append the rows to an existing missing_data.csv (default: the run writes it anew)");
  po::variables_map vm;
  if (auto stop = experiments::parse_driver_flags("missing_data", argc, argv, opts, vm)) return *stop;
  if (vm.count("data")) data_dir = vm["data"].as<std::string>();
  const auto& accepted = experiments::accepted_methods();
  if (std::find(accepted.begin(), accepted.end(), method) == accepted.end()) {
    std::cerr << "missing_data: --method " << method << ": accepted values are " << join(accepted) << "\n";
    return 2;
  }
  std::set<std::string> procedures;
  {
    std::stringstream list(reconstruction);
    for (std::string r; std::getline(list, r, ',');) {
      if (r == "all") procedures.insert({"authors", "per-frame", "sequence"});
      else if (r == "authors" || r == "per-frame" || r == "sequence") procedures.insert(r);
      else {
        std::cerr << "missing_data: --reconstruction " << reconstruction << ": '" << r
                  << "' is not one of authors, per-frame, sequence, all\n";
        return 2;
      }
    }
    if (procedures.empty()) {
      std::cerr << "missing_data: --reconstruction is empty; accepted: authors, per-frame, sequence, all\n";
      return 2;
    }
  }
  if (iterations < 1 || recon_iterations < 1 || seeds < 1 || inducing < 0 || point_starts < 1) {
    std::cerr << "missing_data: --iterations, --reconstruction-iterations and --seeds and --point-starts must be >= 1, --inducing >= 0\n";
    return 2;
  }
  std::vector<int> qs;
  try {
    qs = experiments::parse_int_list("latent-dims", latent_dims, 1, 59);
  } catch (const Error& e) {
    std::cerr << "missing_data: " << e.what() << "\n";
    return 2;
  }
  const bool run_nn = method == "nn" || method == "all";
  const bool run_gplvm = method == "gplvm" || method == "all";

  const std::optional<std::filesystem::path> cmu = data::resolve_cmu35_dir(data_dir);
  data::MissingDataProtocol p;
  bool paper_setting = false;
  if (cmu) {
    data::MissingDataOptions o;
    o.test_trial = test_sequence;
    o.missing_from_frame = missing_from;
    p = data::cmu35_missing_data(*cmu, o);
    paper_setting = test_sequence == 29 && missing_from == 63;
  } else {
    if (!vm["test-sequence"].defaulted())
      throw Error("--test-sequence applies to CMU data only (the generated gait holds out its last walk); pass --data DIR");
    p = data::generated_missing_data({}, vm["missing-from"].defaulted() ? std::nullopt : std::optional<long>(missing_from));
    std::cout << "no --data and no TCLVM_DATA: using the embedded generated gait (pass --data DIR for the CMU files)\n";
  }
  const long train_frames = p.training.frame_count();
  std::cout << "data: " << p.source << "\n"
            << "training: " << p.training.trials.size() << " trials, " << train_frames << " x " << p.training.dim()
            << "; test: " << p.test.name << ", " << p.test.frame_count() << " frames; parts removed from frame "
            << p.missing_from + 1 << " (" << p.missing_rows() << " frames)\n";
  for (const auto& s : p.missing_sets) std::cout << "missing set " << s.name << ": " << s.description << "\n";
  std::cout << std::flush;

  const std::filesystem::path out = out_dir;
  const std::filesystem::path csv = out / "missing_data.csv";
  if (experiments::begin_csv(csv, append)) std::cout << "replacing " << csv.string() << " (--append keeps its rows)\n";
  std::vector<Row> rows;
  const auto record = [&](experiments::Reconstruction r) {
    Row row{std::move(r), {}};
    row.rms = experiments::score(p, row.r);
    append_row(csv, p, row);
    rows.push_back(std::move(row));
  };

  std::optional<experiments::Reconstruction> nn;
  if (run_nn) {
    nn = experiments::nearest_neighbour(p);
    record(*nn);
  }
  // Per q, the first seed's reconstructions (for the trajectory plots).
  std::map<int, std::vector<experiments::Reconstruction>> first_seed;
  if (run_gplvm) {
    for (int q : qs) {
      for (int k = 0; k < seeds; ++k) {
        experiments::GplvmOptions o;
        o.latent_dim = q;
        o.inducing = inducing > 0 ? inducing : experiments::published_inducing(q);
        o.iterations = iterations;
        o.seed = seed + static_cast<unsigned>(k);
        o.device = device;
        o.authors = procedures.count("authors") > 0;
        o.per_frame = procedures.count("per-frame") > 0;
        o.sequence = procedures.count("sequence") > 0;
        o.reconstruction_iterations = recon_iterations;
        o.point_starts = point_starts;
        o.log = &std::cout;
        std::cout << "GP-LVM q=" << q << " M=" << o.inducing << " seed " << o.seed << ": training " << iterations
                  << " iterations on " << train_frames << " frames\n"
                  << std::flush;
        auto rs = experiments::gplvm(p, o);
        for (const auto& r : rs) {
          record(r);
          std::printf("  %-9s reconstruction: leg %s, body %s (%.1f s)\n", r.reconstruction.c_str(),
                      fixed2(rows.back().rms[0]).c_str(), fixed2(rows.back().rms[1]).c_str(), r.reconstruct_seconds);
        }
        if (k == 0) first_seed[q] = std::move(rs);
      }
    }
  }

  std::printf("\n");
  std::printf(kHeader, "method", "q", "M", "recon", "dyn", "seed", "leg", "body", paper_setting ? "published" : "",
              "train s");
  for (const auto& row : rows) print_row(row, paper_setting);
  if (seeds > 1) {
    std::printf("\nover %d seeds (mean +- standard deviation, min .. max):\n", seeds);
    std::map<std::pair<int, std::string>, std::vector<std::pair<double, double>>> groups;
    for (const auto& row : rows)
      if (row.r.method == "gplvm") groups[{*row.r.latent_dim, row.r.reconstruction}].push_back({row.rms[0], row.rms[1]});
    for (const auto& [key, v] : groups) {
      double stats[2][4];  // mean, sd, min, max
      for (int c = 0; c < 2; ++c) {
        double s = 0, ss = 0, lo = INFINITY, hi = -INFINITY;
        for (const auto& e : v) {
          const double x = c == 0 ? e.first : e.second;
          s += x, ss += x * x, lo = std::min(lo, x), hi = std::max(hi, x);
        }
        const double n = static_cast<double>(v.size()), mean = s / n;
        stats[c][0] = mean;
        stats[c][1] = n > 1 ? std::sqrt(std::max(0.0, (ss - n * mean * mean) / (n - 1))) : 0;
        stats[c][2] = lo, stats[c][3] = hi;
      }
      std::printf("GP-LVM q=%d %-9s leg %.2f +- %.2f (%.2f .. %.2f)   body %.2f +- %.2f (%.2f .. %.2f)\n", key.first,
                  key.second.c_str(), stats[0][0], stats[0][1], stats[0][2], stats[0][3], stats[1][0], stats[1][1],
                  stats[1][2], stats[1][3]);
    }
  }
  std::printf("(RMS error in degrees over the removed frames and columns)\n");
  if (!paper_setting) std::printf("(published values apply to CMU-35, test 29, parts removed from frame 63)\n");
  std::cout << "wrote " << csv.string() << "\n";

  for (const auto& [q, rs] : first_seed) {
    std::vector<const experiments::Reconstruction*> ms;
    std::vector<std::string> labels;
    if (nn) ms.push_back(&*nn), labels.push_back("nn");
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
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::printf("total time %.1f s\n", wall);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "missing_data: error: " << e.what() << "\n";
    return 1;
  }
}
