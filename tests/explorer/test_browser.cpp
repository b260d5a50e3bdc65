// The pages in a real browser: headless Chromium loads `tclvm explore` and `tclvm view`
// pages with the network disabled; each screenshot must show the skeleton (its left- and
// right-limb colours), and the browser's NetLog must show no request from the page. The
// checks themselves are shown to fail on a page that requests URLs and draws no skeleton.
#include <catch2/catch.hpp>

#include <fstream>

#include "page_tools.h"
#include "support/json.h"
#include "support/paths.h"

using namespace tclvm::test;

namespace {
struct Shot {
  double distinct = 0, left = 0, right = 0;
  std::string requests;  // one URL a line
};

Shot load(const std::filesystem::path& page, int width, int height) {
  const std::string node = node_or_skip(), chromium = chromium_or_skip();
  const auto png = page.string() + ".png", netlog = page.string() + ".netlog.json";
  chromium_screenshot(chromium, page, png, netlog, width, height);
  const auto colours = run_program(node, {script_path("png_colours.js"), png});
  INFO(colours.err);
  REQUIRE(colours.status == 0);
  const Json c = Json::parse(colours.out, "png_colours.js output");
  CHECK(c.at("width").number() == width);
  CHECK(c.at("height").number() == height);
  const auto requests = run_program(node, {script_path("netlog_requests.js"), netlog});
  INFO(requests.err);
  REQUIRE(requests.status == 0);
  return {c.at("distinct").number(), c.at("left").number(), c.at("right").number(), requests.out};
}
}  // namespace

TEST_CASE("headless Chromium draws the explorer's skeleton offline and the page requests nothing", "[explore][chromium]") {
  const auto& tm = tiny_models();
  const auto dir = temp_dir("browser-explore");
  const auto r = run_tclvm({"explore", "--model", tm.fitc.string(), "--out", dir.string()});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const Shot s = load(dir / "explorer.html", 1100, 720);
  CHECK(s.distinct > 100);  // the variance background alone has dozens of greys
  CHECK(s.left > 150);
  CHECK(s.right > 150);
  CHECK(s.requests.empty());
}

TEST_CASE("headless Chromium draws both skeletons of tclvm view offline and the page requests nothing", "[view][chromium]") {
  const auto& tm = tiny_models();
  const auto dir = temp_dir("browser-view");
  const auto page = dir / "view.html";
  const auto r = run_tclvm({"view", tm.amc.string(), tm.amc.string(), "--out", page.string()});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const Shot s = load(page, 1100, 640);
  CHECK(s.left > 300);  // two skeletons
  CHECK(s.right > 300);
  CHECK(s.requests.empty());
}

TEST_CASE("the browser checks fail on a page that requests URLs and draws no skeleton", "[chromium]") {
  const auto dir = temp_dir("browser-leak");
  const auto page = dir / "leak.html";
  std::ofstream(page) << "<!DOCTYPE html><html><body><p>no skeleton here</p>"
                         "<img src=\"http://tclvm-leak.invalid/a.png\">"
                         "<script>fetch('https://tclvm-leak.invalid/b.json').catch(() => {});</script></body></html>";
  const Shot s = load(page, 600, 400);
  CHECK(s.left == 0);
  CHECK(s.right == 0);
  CHECK(s.requests.find("http://tclvm-leak.invalid/a.png") != std::string::npos);
  CHECK(s.requests.find("https://tclvm-leak.invalid/b.json") != std::string::npos);
}
