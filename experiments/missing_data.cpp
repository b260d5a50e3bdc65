// The missing-data experiment of the paper (Table 1): remove the right leg or the upper
// body from the test trial from a given frame on, predict them with the nearest-neighbour
// baseline and/or the GP-LVM (the published configuration, reconstructed by the authors'
// sequence procedure, the per-frame one and the sequence variant), report RMS errors in
// degrees beside the published values, write every row to DIR/missing_data.csv (naming
// data, test trial and gap), and plot true and predicted trajectories of removed angles.
// The steps live in missing_data/: flags, runs (protocol, methods, plots), report.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "common/csv.h"
#include "common/driver.h"
#include "missing_data/flags.h"
#include "missing_data/report.h"
#include "missing_data/runs.h"

using namespace tclvm;

namespace {

int run(int argc, char** argv) {
  const auto wall0 = std::chrono::steady_clock::now();
  missing_data::Flags f;
  if (auto stop = missing_data::parse_flags(argc, argv, f)) return *stop;
  bool paper_setting = false;
  const data::MissingDataProtocol p = missing_data::load_protocol(f, paper_setting);

  const std::filesystem::path out = f.out_dir;
  const std::filesystem::path csv = out / "missing_data.csv";
  if (experiments::begin_csv(csv, f.append)) std::cout << "replacing " << csv.string() << " (--append keeps its rows)\n";
  const missing_data::Results results = missing_data::run_methods(p, f, csv);

  std::printf("\n");
  missing_data::print_table(results.rows, paper_setting, f.seeds);
  std::cout << "wrote " << csv.string() << "\n";
  missing_data::write_plots(p, results, out, f.no_plots);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::printf("total time %.1f s\n", wall);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return experiments::run_driver("missing_data", run, argc, argv); }
