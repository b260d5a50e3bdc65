// The missing-data experiment of the paper (Table 1): remove the right leg or the upper
// body from the test trial from a given frame on, predict them, report RMS errors in
// degrees beside the published values, and append the row to DIR/missing_data.csv.
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "common/csv.h"
#include "common/missing_data_methods.h"
#include "data/data_source.h"
#include "data/generated.h"
#include "data/missing_data_protocol.h"
#include "util/error.h"

namespace po = boost::program_options;
using namespace tclvm;

namespace {

struct Published {
  const char* label;
  double leg, body;
};

// Table 1 of the paper (CMU-35, test 35_29, parts removed from frame 63).
std::optional<Published> published(const std::string& method) {
  if (method == "nn") return Published{"nearest neighbour", 4.11, 3.20};
  return std::nullopt;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

experiments::Reconstruction run_method(const std::string& method, const data::MissingDataProtocol& p) {
  if (method == "nn") return experiments::nearest_neighbour(p);
  throw Error("--method " + method + ": accepted values are " + join(experiments::accepted_methods()));
}

std::string fixed2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

int run(int argc, char** argv) {
  std::string method, out_dir;
  std::optional<std::string> data_dir;
  int test_sequence = 29;
  long missing_from = 63;
  po::options_description opts(
      "missing_data: the missing-data experiment (Table 1 of the paper)\n"
      "usage: missing_data --method nn [--data DIR] [--test-sequence NN] [--missing-from FRAME] [--out DIR]\n"
      "options");
  opts.add_options()("help,h", "print this help")
      ("method", po::value<std::string>(&method)->required(), ("reconstruction method; accepted: " + join(experiments::accepted_methods())).c_str())
      ("data", po::value<std::string>(), "CMU subject-35 folder (35.asf and 30fps/35_NN.amc, or a folder holding cmu35/); "
                                         "default $TCLVM_DATA, else the embedded generated gait")
      ("test-sequence", po::value<int>(&test_sequence)->default_value(29), "CMU test trial 35_NN (the others of the protocol's 31 train)")
      ("missing-from", po::value<long>(&missing_from)->default_value(63),
       "1-based frame of the test trial's 59-dim sequence from which the parts are removed")
      ("out", po::value<std::string>(&out_dir)->default_value("./out"), "folder for missing_data.csv (rows are appended)");
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(opts).run(), vm);
    if (vm.count("help")) {
      std::cout << opts << "\n";
      return 0;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "missing_data: " << e.what() << "\n\n" << opts << "\n";
    return 2;
  }
  if (vm.count("data")) data_dir = vm["data"].as<std::string>();
  const auto& accepted = experiments::accepted_methods();
  if (std::find(accepted.begin(), accepted.end(), method) == accepted.end()) {
    std::cerr << "missing_data: --method " << method << ": accepted values are " << join(accepted) << "\n";
    return 2;
  }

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

  const auto start = std::chrono::steady_clock::now();
  const experiments::Reconstruction r = run_method(method, p);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<double> rms = experiments::score(p, r);

  const auto pub = published(method);
  std::printf("\n%-20s %9s %9s   %s\n", "method", "leg", "body", paper_setting ? "published leg / body" : "");
  std::printf("%-20s %9s %9s   %s\n", pub ? pub->label : method.c_str(), fixed2(rms[0]).c_str(), fixed2(rms[1]).c_str(),
              (paper_setting && pub) ? (fixed2(pub->leg) + " / " + fixed2(pub->body)).c_str() : "");
  std::printf("(RMS error in degrees over the removed frames and columns; reconstruction took %.3f s)\n", seconds);
  if (!paper_setting) std::printf("(published values apply to CMU-35, test 29, parts removed from frame 63)\n");

  const std::filesystem::path csv = std::filesystem::path(out_dir) / "missing_data.csv";
  experiments::append_csv_row(csv, {"method", "latent_dim", "inducing", "leg_rms_deg", "body_rms_deg", "train_seconds"},
                              {r.method, r.latent_dim ? std::to_string(*r.latent_dim) : "",
                               r.inducing ? std::to_string(*r.inducing) : "", experiments::csv_number(rms[0]),
                               experiments::csv_number(rms[1]), experiments::csv_number(r.train_seconds)});
  std::cout << "wrote " << csv.string() << "\n";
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
