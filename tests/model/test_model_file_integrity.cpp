// Model-file integrity (issues #10, #18): every refusal of the container (Archive::load)
// on its own, and every record checked against the others on load (validate_model_archive),
// each with a file whose checksum is valid, so that only the check under test can refuse it.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "compute/make_backend.h"
#include "model/archive.h"
#include "model/latent_variable_model.h"
#include "model/model_builder.h"
#include "model/model_info.h"
#include "support/backends.h"
#include "support/paths.h"
#include "support/text.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::model;
using Catch::Matchers::Contains;

namespace {
Eigen::MatrixXd wave(Index N, Index D) {
  Eigen::MatrixXd Y(N, D);
  for (Index i = 0; i < N; ++i)
    for (Index j = 0; j < D; ++j) Y(i, j) = std::sin(0.3 * i + j) + 0.1 * j * std::cos(0.7 * i);
  return Y;
}
// FITC with free inducing points, an MLP back-constraint on every dimension and exact GP
// dynamics over two sequences: every record kind the validation looks at.
std::unique_ptr<LatentVariableModel> full_model(bool free_inducing = true) {
  ModelSpec s;
  s.model.latent_dim = 2;
  s.model.inducing = 6;
  s.model.tie_inducing = !free_inducing;
  s.model.mapping.approx = Approximation::Fitc;
  s.back_constraint = BackConstraintSpec::parse("mlp:3");
  s.dynamics = Dynamics::Gp;
  return build_model(test::cpu_backend(), s, wave(20, 4), {}, make_sequences({12, 8}, {"walk", "run"}));
}
std::string write(const std::filesystem::path& dir, const std::string& name, const std::string& bytes) {
  const std::string p = (dir / name).string();
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}
// The archive of a good model with one record replaced; saved with a valid checksum.
template <class F>
std::string edited(const std::filesystem::path& dir, const std::string& name, F&& edit, bool free_inducing = true) {
  Archive a = full_model(free_inducing)->to_archive();
  edit(a);
  const std::string p = (dir / name).string();
  a.save(p);
  return p;
}
void put_u64(std::string& b, std::size_t at, std::uint64_t v) { std::memcpy(&b[at], &v, 8); }
void put_u32(std::string& b, std::size_t at, std::uint32_t v) { std::memcpy(&b[at], &v, 4); }
// Re-computes the header checksum after a payload edit, so only the edited field is wrong.
void fix_crc(std::string& b) {
  put_u32(b, 12, crc32(reinterpret_cast<const unsigned char*>(b.data()) + 32, b.size() - 32));
}
// The model file at `path` is refused on load and by `tclvm info`, naming the file, the
// record and `what` is wrong with it.
void refused(const std::string& path, const std::string& record, const std::string& what) {
  INFO(record);
  const std::string head = path + ": record '" + record + "'";
  CHECK_THROWS_WITH(LatentVariableModel::load(test::cpu_backend(), path), Contains(head) && Contains(what));
  CHECK_THROWS_WITH(describe_model_file(path), Contains(head) && Contains(what));  // tclvm info
}
}  // namespace

TEST_CASE("a good model file loads, and models with empty records round-trip", "[model][file][integrity]") {
  const auto dir = test::temp_dir("integrity_ok");
  const std::string path = (dir / "m.tclvm").string();
  auto m = full_model();
  m->save(path);
  auto l = LatentVariableModel::load(test::cpu_backend(), path);
  CHECK(l->params() == m->params());
  // Exact GP: mapping.Z is 0 x q and mapping.tied_indices empty (once a null memcpy).
  ModelConfig c;
  c.latent_dim = 2;
  c.mapping.approx = Approximation::Full;
  LatentVariableModel exact(test::cpu_backend(), c, wave(15, 3), {});
  exact.save(path);
  CHECK(LatentVariableModel::load(test::cpu_backend(), path)->params() == exact.params());
  CHECK(Archive::load(path).matrix("mapping.Z").rows() == 0);
  // No temporary stays next to the file.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.path().filename().string() != "m.tclvm";
  CHECK(files == 0);
}

TEST_CASE("each refusal of the model-file container, on its own", "[model][file][integrity]") {
  const auto dir = test::temp_dir("integrity_container");
  const std::string good = (dir / "good.tclvm").string();
  full_model()->save(good);
  const std::string b = test::read_all(good);
  REQUIRE_NOTHROW(Archive::load(good));
  SECTION("missing") { CHECK_THROWS_WITH(Archive::load((dir / "none.tclvm").string()), Contains("cannot open model file")); }
  SECTION("a directory") { CHECK_THROWS_WITH(Archive::load(dir.string()), Contains(dir.string()) && Contains("is a directory")); }
  SECTION("not a regular file") { CHECK_THROWS_WITH(Archive::load("/dev/null"), Contains("not a regular file")); }
  SECTION("wrong magic") { CHECK_THROWS_WITH(Archive::load(write(dir, "magic", "TCLVMXXX" + b.substr(8))), Contains("not a tclvm model file")); }
  SECTION("shorter than the header") { CHECK_THROWS_WITH(Archive::load(write(dir, "short", b.substr(0, 20))), Contains("shorter than the 32-byte header")); }
  SECTION("newer version") {
    std::string e = b;
    put_u32(e, 8, 2);
    CHECK_THROWS_WITH(Archive::load(write(dir, "newer", e)), Contains("version 2 is newer"));
  }
  SECTION("version 0") {
    std::string e = b;
    put_u32(e, 8, 0);
    CHECK_THROWS_WITH(Archive::load(write(dir, "v0", e)), Contains("format version 0"));
  }
  SECTION("payload shorter than announced") {
    CHECK_THROWS_WITH(Archive::load(write(dir, "trunc", b.substr(0, b.size() - 8))), Contains("truncated model file: header announces"));
  }
  SECTION("bytes after the payload") { CHECK_THROWS_WITH(Archive::load(write(dir, "tail", b + "x")), Contains("1 bytes after the announced payload")); }
  SECTION("checksum") {
    std::string e = b;
    e[b.size() - 3] ^= 0x01;
    CHECK_THROWS_WITH(Archive::load(write(dir, "crc", e)), Contains("checksum mismatch"));
  }
  SECTION("record count beyond the records") {
    std::string e = b;
    std::uint64_t count;
    std::memcpy(&count, &e[16], 8);
    put_u64(e, 16, count + 1);
    CHECK_THROWS_WITH(Archive::load(write(dir, "count", e)), Contains("runs past the end of the payload"));
  }
  SECTION("record count below the records") {
    std::string e = b;
    std::uint64_t count;
    std::memcpy(&count, &e[16], 8);
    put_u64(e, 16, count - 1);
    CHECK_THROWS_WITH(Archive::load(write(dir, "fewer", e)), Contains("payload bytes after the last of"));
  }
  // The first record starts at byte 32: name length (u32), name, type (u8), rows, cols (i64).
  std::uint32_t len;
  std::memcpy(&len, &b[32], 4);
  const std::size_t type_at = 36 + len, rows_at = type_at + 1;
  SECTION("unknown record type") {
    std::string e = b;
    e[type_at] = 9;
    fix_crc(e);
    CHECK_THROWS_WITH(Archive::load(write(dir, "type", e)), Contains("unknown type 9"));
  }
  SECTION("negative shape") {
    std::string e = b;
    put_u64(e, rows_at, static_cast<std::uint64_t>(-5));
    fix_crc(e);
    CHECK_THROWS_WITH(Archive::load(write(dir, "neg", e)), Contains("impossible shape -5x"));
  }
  SECTION("a record twice") {  // the first record's bytes again at the end, the header counting it
    std::int64_t rows, cols;
    std::memcpy(&rows, &b[rows_at], 8);
    std::memcpy(&cols, &b[rows_at + 8], 8);
    const std::size_t size = 4 + len + 1 + 16 + static_cast<std::size_t>(b[type_at] == 3 ? rows : rows * cols * 8);
    std::string e = b + b.substr(32, size);
    std::uint64_t count, payload;
    std::memcpy(&count, &e[16], 8);
    std::memcpy(&payload, &e[24], 8);
    put_u64(e, 16, count + 1);
    put_u64(e, 24, payload + size);
    fix_crc(e);
    CHECK_THROWS_WITH(Archive::load(write(dir, "twice", e)),
                      Contains("record '" + b.substr(36, len) + "' appears twice"));
  }
  SECTION("a record longer than the payload") {
    std::string e = b;
    put_u64(e, rows_at, 1u << 20);
    fix_crc(e);
    CHECK_THROWS_WITH(Archive::load(write(dir, "long", e)), Contains("runs past the end of the payload"));
  }
}

TEST_CASE("each record is checked against the others on load, naming file and record", "[model][file][integrity]") {
  const auto dir = test::temp_dir("integrity_records");
  refused(edited(dir, "x0", [](Archive& a) { a.put("latent.X", Eigen::MatrixXd(0, 2)); }), "latent.X", "is 0x2, expected 20x2");
  refused(edited(dir, "xnan", [](Archive& a) {
            Eigen::MatrixXd X = a.matrix("latent.X");
            X(3, 1) = std::nan("");
            a.put("latent.X", X);
          }),
          "latent.X", "entry (3, 1) is nan");
  refused(edited(dir, "z0", [](Archive& a) { a.put("mapping.Z", Eigen::MatrixXd(0, 2)); }), "mapping.Z", "M = 0 inducing points");
  refused(edited(dir, "zq", [](Archive& a) { a.put("mapping.Z", Eigen::MatrixXd::Zero(6, 3)); }), "mapping.Z", "is 6x3, expected 6x2");
  refused(edited(dir, "tied", [](Archive& a) { a.put_ints("mapping.tied_indices", {0, 5, 20}); a.put("mapping.Z", Eigen::MatrixXd::Zero(3, 2)); }, false),
          "mapping.tied_indices", "frame 20, expected a frame in [0, N = 20)");
  refused(edited(dir, "bcneg", [](Archive& a) { a.put_ints("back_constraint.0.dims", {0, -1}); }), "back_constraint.0.dims",
          "latent dimension -1");
  refused(edited(dir, "bcq", [](Archive& a) { a.put_ints("back_constraint.0.dims", {0, 2}); }), "back_constraint.0.dims",
          "latent dimension 2, the latent space (model.latent_dim) has q = 2");
  refused(edited(dir, "bctwice", [](Archive& a) { a.put_ints("back_constraint.0.dims", {1, 1}); }), "back_constraint.0.dims",
          "a second time");
  refused(edited(dir, "bcf", [](Archive& a) { a.put("back_constraint.0.features", Eigen::MatrixXd::Zero(19, 4)); }),
          "back_constraint.0.features", "expected N = 20 rows");
  refused(edited(dir, "scale", [](Archive& a) { a.put("data.scale", Eigen::MatrixXd(Eigen::Vector4d(1, 0, 1, 1))); }), "data.scale",
          "entry 1 is 0.000000, expected >= 1e-100");
  refused(edited(dir, "bias", [](Archive& a) { a.put("data.bias", Eigen::MatrixXd::Zero(3, 1)); }), "data.bias", "is 3x1, expected 4x1");
  refused(edited(dir, "q", [](Archive& a) { a.put("model.latent_dim", std::int64_t(5)); }), "model.latent_dim", "expected an integer in [1, 4]");
  refused(edited(dir, "seq", [](Archive& a) { a.put_ints("dynamics.sequence_lengths", {12, 9}); }), "dynamics.sequence_starts",
          "sequence 1 covers rows [12, 12 + 9)");
  refused(edited(dir, "seqn", [](Archive& a) { a.put_ints("dynamics.sequence_lengths", {12}); }), "dynamics.sequence_lengths",
          "has 1 entries, dynamics.sequence_starts 2");
  refused(edited(dir, "beta", [](Archive& a) { a.put("mapping.log_beta", std::numeric_limits<double>::infinity()); }),
          "mapping.log_beta", "expected a finite number");
  refused(edited(dir, "iters", [](Archive& a) { a.put("training.iterations", std::int64_t(-3)); }), "training.iterations", "is -3");
  refused(edited(dir, "y", [](Archive& a) { a.put("data.Y", Eigen::MatrixXd::Zero(1, 4)); }), "data.Y", "at least 2 frames");
  refused(edited(dir, "frame", [](Archive& a) { a.put("data.pose_frame", std::string("sideways")); }), "data.pose_frame",
          "is 'sideways', expected world or heading");
  refused(edited(dir, "frame4", [](Archive& a) { a.put("data.pose_frame", std::string("heading")); }), "data.pose_frame",
          "the 59-dim pose vector's frame, but data.Y has 4 columns");
}

// Finite but absurd values and structure the fuzzing found accepted (a log_beta of 1e308
// trained to "convergence" at an objective of 1e308; overlapping sequences trained the run
// dynamics on walk frames; a kernel nested 50000 deep ran the stack out).
TEST_CASE("absurd values, bad flags, overlapping sequences and bad kernels are refused on load", "[model][file][integrity]") {
  const auto dir = test::temp_dir("integrity_absurd");
  const auto scaled = [](const std::string& name, Index i, double v) {
    return [=](Archive& a) {
      Eigen::MatrixXd m = a.matrix(name);
      m(i, 0) = v;
      a.put(name, m);
    };
  };
  refused(edited(dir, "beta", [](Archive& a) { a.put("mapping.log_beta", 1e308); }), "mapping.log_beta",
          "expected a log-parameter whose exp is positive and finite");
  refused(edited(dir, "beta2", [](Archive& a) { a.put("mapping.log_beta", -800.0); }), "mapping.log_beta", "is -800");
  // -745.13: exp of it is the smallest double, which training can reach; it loads.
  CHECK_NOTHROW(LatentVariableModel::load(test::cpu_backend(), edited(dir, "kp745", [](Archive& a) {
    Eigen::MatrixXd p = a.matrix("mapping.kernel_params");
    p(0, 0) = -745.133;
    a.put("mapping.kernel_params", p);
  })));
  refused(edited(dir, "kp", scaled("mapping.kernel_params", 0, 710)), "mapping.kernel_params", "entry (0, 0) is 710");
  refused(edited(dir, "kn", [](Archive& a) { a.put("mapping.kernel_params", Eigen::MatrixXd::Zero(2, 1)); }),
          "mapping.kernel_params", "has 2 values, the kernel (mapping.kernel) takes");
  refused(edited(dir, "ks", [](Archive& a) { a.put("mapping.kernel", std::string("sum(rbf,matern7)")); }), "mapping.kernel",
          "unknown kernel 'matern7'");
  std::string deep;
  for (int i = 0; i < 50000; ++i) deep += "sum(";
  deep += "rbf" + std::string(50000, ')');
  refused(edited(dir, "kdeep", [&](Archive& a) { a.put("mapping.kernel", deep); }), "mapping.kernel", "longer than 4096");
  refused(edited(dir, "jit", [](Archive& a) { a.put("mapping.jitter", 1e300); }), "mapping.jitter", "a jitter in [0, 1e6]");
  refused(edited(dir, "x", [](Archive& a) {
            Eigen::MatrixXd X = a.matrix("latent.X");
            X(0, 0) = 1e308;
            a.put("latent.X", X);
          }),
          "latent.X", "a latent coordinate of magnitude <= 1e8");
  refused(edited(dir, "z", [](Archive& a) {
            Eigen::MatrixXd Z = a.matrix("mapping.Z");
            Z(2, 1) = -1e12;
            a.put("mapping.Z", Z);
          }),
          "mapping.Z", "entry (2, 1)");
  refused(edited(dir, "tie", [](Archive& a) { a.put("model.tie_inducing", std::int64_t(2)); }), "model.tie_inducing",
          "expected an integer in [0, 1]");
  refused(edited(dir, "hyp", [](Archive& a) { a.put("mapping.hyperprior", std::int64_t(5)); }), "mapping.hyperprior",
          "expected an integer in [0, 1]");
  refused(edited(dir, "diff", [](Archive& a) { a.put("dynamics.difference", std::int64_t(7)); }), "dynamics.difference",
          "expected an integer in [0, 1]");
  refused(edited(dir, "djit", [](Archive& a) { a.put("dynamics.walk.jitter", std::nan("")); }), "dynamics.walk.jitter",
          "expected a finite number");
  refused(edited(dir, "djit2", [](Archive& a) { a.put("dynamics.run.jitter", -1.0); }), "dynamics.run.jitter",
          "a jitter in [0, 1e6]");
  refused(edited(dir, "dp", scaled("dynamics.walk.params", 1, -1e9)), "dynamics.walk.params", "entry (1, 0)");
  refused(edited(dir, "dk", [](Archive& a) { a.put("dynamics.kernel", std::string("sum(rbf")); }), "dynamics.kernel",
          "expected ',' or ')'");
  refused(edited(dir, "overlap", [](Archive& a) {
            a.put_ints("dynamics.sequence_starts", {0, 10});
            a.put_ints("dynamics.sequence_lengths", {12, 8});
          }),
          "dynamics.sequence_starts", "sequences 0 (rows [0, 12)) and 1 (from row 10) overlap");
  refused(edited(dir, "ybig", scaled("data.Y", 3, 1e300)), "data.Y", "a value of magnitude <= 1e100");
  refused(edited(dir, "stiny", scaled("data.scale", 0, 1e-320)), "data.scale", "expected >= 1e-100");
  refused(edited(dir, "ls", [](Archive& a) {
            a.put("mapping.learn_scales", std::int64_t(1));
            a.put("mapping.log_scales", Eigen::MatrixXd(Eigen::Vector4d(1000, 0, 0, 0)));
          }),
          "mapping.log_scales", "entry (0, 0) is 1000");
  refused(edited(dir, "names", [](Archive& a) { a.put("mapping.kernel_param_names", std::string("a\nb\nc\nd")); }),
          "mapping.kernel_param_names", "does not name the kernel's parameters");
  refused(edited(dir, "tied0", [](Archive& a) { a.put("model.tie_inducing", std::int64_t(0)); }, false),
          "mapping.tied_indices", "but model.tie_inducing says the inducing points are free");
  refused(edited(dir, "tied1", [](Archive& a) { a.put("model.tie_inducing", std::int64_t(1)); }), "mapping.tied_indices",
          "has 0 entries, but model.tie_inducing says the inducing points are tied to frames");
  // A BVH hierarchy that does not parse, or whose channels are not the data's columns.
  refused(edited(dir, "bvh", [](Archive& a) { a.put("data.bvh_hierarchy", std::string("HIERARCHY\nROOT")); }),
          "data.bvh_hierarchy", "is not a BVH hierarchy");
  refused(edited(dir, "bvhc", [](Archive& a) {
            a.put("data.bvh_hierarchy", std::string("HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n "
                                                    "End Site\n {\n OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 0\n"
                                                    "Frame Time: 0.1\n"));
          }),
          "data.bvh_hierarchy", "has 1 channels, data.Y 4 columns");
  // A renamed term was loaded from its kind's own records; a kind twice as the first again.
  refused(edited(dir, "tname", [](Archive& a) { a.put_lines("terms.names", {"mapping", "x_prior", "lle"}); }),
          "terms.names", "names term 2 (of kind 'gpdm') 'lle', expected 'dynamics'");
  refused(edited(dir, "tkind", [](Archive& a) {
            a.put_lines("terms.names", {"mapping", "dynamics", "dynamics"});
            a.put_lines("terms.kinds", {"gp_mapping", "gpdm", "gpdm"});
          }),
          "terms.kinds", "has kind 'gpdm' twice");
  refused(edited(dir, "tfirst", [](Archive& a) { a.put_lines("terms.kinds", {"gpdm", "gaussian_prior", "gp_mapping"}); }),
          "terms.kinds", "starts with 'gpdm', expected gp_mapping");
  refused(edited(dir, "tcount", [](Archive& a) { a.put_lines("terms.names", {"mapping"}); }), "terms.names",
          "has 1 names for 3 kinds");
  // Loaded, these gave a non-finite objective (Python fuzzing).
  refused(edited(dir, "xprior", [](Archive& a) { a.put("x_prior.variance", 1e308); }), "x_prior.variance",
          "a variance in [1e-100, 1e100]");
  refused(edited(dir, "start", [](Archive& a) { a.put("dynamics.start_variance", 1e-320); }), "dynamics.start_variance",
          "a variance in [1e-100, 1e100]");
}
