#include "missing_data/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>

#include "common/csv.h"
#include "mocap/pose59.h"
#include "util/error.h"

namespace tclvm::missing_data {

std::string fixed2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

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

// The table's columns; `recon` as wide as the longest label (at least 10), so that the
// variants' labels (sequence-a-w-d) do not push the later columns out of line.
const char* kHeader = "%-18s %3s %4s %-*s %-5s %5s %7s %7s   %-13s %9s\n";

void print_row(const Row& row, bool paper_setting, int recon_width) {
  const auto& r = row.r;
  const auto pub = published(r.method, r.latent_dim);
  std::printf(kHeader, r.method == "nn" ? "nearest neighbour" : "GP-LVM", r.latent_dim ? std::to_string(*r.latent_dim).c_str() : "-",
              r.inducing ? std::to_string(*r.inducing).c_str() : "-", recon_width, r.reconstruction.empty() ? "-" : r.reconstruction.c_str(),
              r.dynamics.empty() ? "-" : r.dynamics.c_str(), r.seed ? std::to_string(*r.seed).c_str() : "-", fixed2(row.rms[0]).c_str(), fixed2(row.rms[1]).c_str(),
              (paper_setting && pub) ? (fixed2(pub->leg) + " / " + fixed2(pub->body)).c_str() : "",
              fixed2(r.train_seconds).c_str());
  std::fflush(stdout);
}

}  // namespace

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

void print_table(const std::vector<Row>& rows, bool paper_setting, int seeds) {
  int recon_width = 10;
  for (const auto& row : rows) recon_width = std::max(recon_width, static_cast<int>(row.r.reconstruction.size()));
  std::printf(kHeader, "method", "q", "M", recon_width, "recon", "dyn", "seed", "leg", "body",
              paper_setting ? "published" : "", "train s");
  for (const auto& row : rows) print_row(row, paper_setting, recon_width);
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
}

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

}  // namespace tclvm::missing_data
