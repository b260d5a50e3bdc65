// The pages in a real browser: headless Chromium loads `tclvm explore` and `tclvm view`
// pages with the network disabled; each screenshot must show the skeleton (its left- and
// right-limb colours), and the browser's NetLog must show no request from the page. The
// checks themselves are shown to fail on a page that requests URLs and draws no skeleton.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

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

TEST_CASE("dragging on the explorer's latent plot draws a path that plays, and sliders move the hidden dimension",
          "[explore][chromium]") {
  const std::string chromium = chromium_or_skip();
  const auto& tm = tiny_models();
  const auto dir = temp_dir("browser-drag");
  const auto r = run_tclvm({"explore", "--model", tm.fitc.string(), "--out", dir.string()});
  REQUIRE(r.status == 0);
  std::stringstream page, probe;
  page << std::ifstream(dir / "explorer.html").rdbuf();
  probe << std::ifstream(script_path("drag_probe.js")).rdbuf();
  std::string html = page.str();
  const auto end = html.rfind("</body>");
  REQUIRE(end != std::string::npos);
  html.insert(end, "<script>" + probe.str() + "</script>\n");
  const auto probed = dir / "probed.html";
  std::ofstream(probed) << html;
  std::string dom = chromium_dom(chromium, probed);
  INFO(dom.substr(0, 2000));
  CHECK(dom.find("data-error=\"") == std::string::npos);  // the attribute, not the probe's own text
  const auto at = dom.find("data-result=\"");
  REQUIRE(at != std::string::npos);
  std::string json = dom.substr(at + 13, dom.find('"', at + 13) - at - 13);
  for (std::size_t p; (p = json.find("&quot;")) != std::string::npos;) json.replace(p, 6, "\"");
  const Json result = Json::parse(json, "probe result");
  CHECK(result.at("animation").string() == "drawn path");
  CHECK(result.at("frames").number() >= 2);
  CHECK(result.at("playing").boolean());
  CHECK(result.at("status").string().find("log variance") != std::string::npos);
  // The one hidden dimension (q = 3, x2) follows its slider to the top of its range (the
  // slider moves in 200 steps, so the top may be up to one step below max).
  const double lo = result.at("min").number(), hi = result.at("max").number();
  CHECK(result.at("rest")[2].number() == result.at("value").number());
  CHECK(result.at("value").number() >= hi - (hi - lo) / 199);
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
