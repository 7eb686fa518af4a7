#include "sphereguard/report/html_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "report/report_data.hpp"
#include "report/surface_simplify.hpp"
#include "report/svg_plot.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/surface/virtual_surface.hpp"
#include "support/cli_runner.hpp"

namespace sphereguard {
namespace {

using testing::read_file;
using testing::TempDir;

// The small test scene: a plate and a straight path that leaves the arm's reach (UNSAFE).
const BridgeRun& plate_run() {
  static const BridgeRun run =
      run_bridge_job(load_scene_file(SPHEREGUARD_TEST_DATA "/report/plate.yaml"), {});
  return run;
}

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos;
       at = text.find(needle, at + 1)) {
    ++n;
  }
  return n;
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// The JSON block the viewer reads.
nlohmann::json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"sg-data\">";
  const std::size_t begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const std::size_t end = html.find("</script>", begin);
  return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

TEST(ReportBase64, MatchesRfc4648Vectors) {
  const std::pair<std::string, std::string> vectors[] = {{"", ""},
                                                         {"f", "Zg=="},
                                                         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="},
                                                         {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [in, out] : vectors) {
    EXPECT_EQ(internal::base64_encode(in.data(), in.size()), out) << in;
  }
}

TEST(ReportBase64, ArraysAreLittleEndian) {
  EXPECT_EQ(internal::base64_float32({1.0f}), "AACAPw==");  // 00 00 80 3f
  EXPECT_EQ(internal::base64_uint32({0x04030201u}), "AQIDBA==");
}

TEST(SvgPlot, NiceTicksCoverTheRangeWithRoundSteps) {
  const std::pair<double, double> ranges[] = {
      {-170, 165}, {0.0093, 0.386}, {1, 88}, {5, 5}, {-0.001, 0.0}};
  for (const auto& [lo, hi] : ranges) {
    const std::vector<double> t = internal::nice_ticks(lo, hi);
    ASSERT_GE(t.size(), 2u);
    EXPECT_LE(t.front(), lo);
    EXPECT_GE(t.back(), hi);
    EXPECT_LE(t.size(), 13u);
    const double step = t[1] - t[0];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 ||
                std::abs(mantissa - 5) < 1e-6)
        << step;
  }
}

TEST(SvgPlot, GapsLonePointsCursorAndEscaping) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  internal::LinePlot plot;
  plot.title = "a <title> & more";
  plot.series = {{"q<1>", "#123456", {1, 2, nan, 4, 5, nan, 7}}};
  plot.failed = {false, false, true, false, false, true, false};
  plot.id = "p";
  plot.cursor = true;
  const std::string svg = internal::line_plot_svg(plot);
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"p\"", 0), 0u);
  EXPECT_EQ(count(svg, "<svg"), 1u);
  EXPECT_EQ(count(svg, "</svg>"), 1u);
  EXPECT_NE(svg.find("a &lt;title&gt; &amp; more"), std::string::npos);
  EXPECT_NE(svg.find("q&lt;1&gt;"), std::string::npos);
  EXPECT_EQ(svg.find("q<1>"), std::string::npos);
  // Three runs of data: [1, 2], [4, 5] and the lone 7 (a dot).
  const std::size_t path = svg.find("<path fill=\"none\"");
  const std::string d = svg.substr(path, svg.find("</path>", path) - path);
  EXPECT_EQ(count(d, "M"), 3u);
  EXPECT_EQ(count(svg, "<circle"), 1u);
  EXPECT_EQ(count(svg, "fill=\"#fbd5d5\""), 3u);  // failed waypoints shaded, and the legend
  EXPECT_NE(svg.find("data-count=\"7\""), std::string::npos);
  EXPECT_NE(svg.find("class=\"sg-cursor\""), std::string::npos);
}

TEST(SvgPlot, NoDataSaysSo) {
  internal::LinePlot plot;
  plot.series = {{"d1", "#000", {std::numeric_limits<double>::quiet_NaN()}}};
  EXPECT_NE(internal::line_plot_svg(plot).find("no solved waypoint"), std::string::npos);
}

TEST(SurfaceSimplify, VerticesStayOnTheirSpheresAndTrianglesFaceOut) {
  SphereSet set(0.02);
  set.add(Vec3(0, 0, 0));
  set.add(Vec3(0.03, 0, 0));  // overlaps the first
  set.add(Vec3(0.5, 0.2, 0.1));
  const SphereIndex index(set);
  VirtualSurfaceOptions options;
  options.resolution = 0.004;
  const TriangleMesh full = virtual_surface_mesh(index.spheres(), options);
  const TriangleMesh light = internal::cluster_on_spheres(full, index, 2);
  ASSERT_FALSE(light.empty());
  EXPECT_LT(light.triangles.size(), full.triangles.size() / 4);
  EXPECT_LE(light.vertices.size(), 3u * 24u);
  for (const Vec3& p : light.vertices) {  // on the boundary of one sphere, outside or on the rest
    double on_sphere = 1.0;
    for (std::size_t j = 0; j < index.spheres().size(); ++j) {
      on_sphere = std::min(on_sphere, std::abs((p - index.spheres().center(j)).norm() - 0.02));
    }
    EXPECT_LT(on_sphere, 1e-6);
  }
  // Triangles with all corners on one sphere face away from its centre (those across the
  // crease between the overlapping pair may fold a little, and are left out here).
  auto sphere_of = [&](const Vec3& p) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < index.spheres().size(); ++j) {
      if ((p - index.spheres().center(j)).norm() < (p - index.spheres().center(best)).norm())
        best = j;
    }
    return best;
  };
  std::size_t same = 0, outward = 0;
  for (const auto& t : light.triangles) {
    const Vec3 &a = light.vertices[t[0]], &b = light.vertices[t[1]], &c = light.vertices[t[2]];
    const std::size_t j = sphere_of(a);
    if (sphere_of(b) != j || sphere_of(c) != j) continue;
    ++same;
    outward += (b - a).cross(c - a).dot((a + b + c) / 3.0 - index.spheres().center(j)) > 0.0;
  }
  EXPECT_GT(same, light.triangles.size() / 2);
  EXPECT_EQ(outward, same);
  EXPECT_THROW(internal::cluster_on_spheres(full, index, 0), InputError);
}

TEST(HtmlReport, FailedRunStillGivesACompletePageWithTheUnsafeVerdict) {
  const BridgeRun& run = plate_run();
  ASSERT_FALSE(run.track.collision_free);
  const std::string html = bridge_report_html(run);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("sg-verdict-unsafe"), std::string::npos);
  EXPECT_NE(html.find(">" + bridge_verdict(run) + "</div>"), std::string::npos);
  EXPECT_NE(html.find("data-viewer-ready=\"false\""), std::string::npos);
  // Nothing to load (the browser test checks the requests), and only our three scripts close.
  EXPECT_EQ(lower(html).find("<link"), std::string::npos);
  EXPECT_EQ(lower(html).find(" src="), std::string::npos);
  EXPECT_EQ(lower(html).find(" href="), std::string::npos);
  EXPECT_EQ(count(lower(html), "</script"), 3u);
  EXPECT_EQ(count(html, "<svg"), 2u);

  const nlohmann::json data = page_data(html);
  EXPECT_EQ(data["format"], 1);
  EXPECT_EQ(data["verdict"], bridge_verdict(run));
  EXPECT_FALSE(data["safe"].get<bool>());
  const std::size_t env = run.environment.spheres().size();
  EXPECT_EQ(data["env_spheres"]["count"], env);
  EXPECT_EQ(data["env_spheres"]["centers_f32"].get<std::string>().size(), (12 * env + 2) / 3 * 4);
  EXPECT_EQ(data["boxes"].size(), run.scene.structure.boxes.size());
  ASSERT_TRUE(data["surface"].is_object());
  EXPECT_GT(data["surface"]["triangles"].get<int>(), 0);
  ASSERT_EQ(data["waypoints"].size(), run.path.size());
  int failed = 0;
  for (std::size_t w = 0; w < run.path.size(); ++w) {
    const nlohmann::json& entry = data["waypoints"][w];
    EXPECT_EQ(entry["solved"].get<bool>(), run.track.waypoints[w].solved);
    if (!entry["solved"].get<bool>()) {
      ++failed;
      EXPECT_FALSE(entry["failure"].get<std::string>().empty());
      continue;
    }
    const nlohmann::json& pose = entry["pose"];
    ASSERT_TRUE(pose.is_object());
    EXPECT_EQ(pose["spheres"].size(), run.spheres.spheres.size());
    EXPECT_EQ(pose["joints"].size(), 6u);
    EXPECT_EQ(entry["q_deg"].size(), 6u);
    EXPECT_EQ(entry["d"].size(), run.spheres.spheres.size() + 2);
    // The nozzle tip is where the stand-off puts it: standoff from the target, within tolerance.
    const Vec3 tip(pose["tip"][0], pose["tip"][1], pose["tip"][2]);
    EXPECT_NEAR((tip - run.path[w].position).norm(), run.scene.task.standoff, 0.006);
  }
  EXPECT_EQ(failed, static_cast<int>(run.path.size()) - run.track.solved);
  EXPECT_GT(failed, 0);
}

TEST(HtmlReport, DefaultBridgeReportIsSafeAndSmall) {
  const BridgeRun run = run_bridge_job(default_scene(), {});
  const std::string html = bridge_report_html(run);
  EXPECT_NE(html.find("sg-verdict-safe"), std::string::npos);
  EXPECT_LT(html.size(), 10u << 20);  // the budget for the default run
  const nlohmann::json data = page_data(html);
  EXPECT_EQ(data["waypoints"].size(), 88u);
  EXPECT_EQ(data["env_spheres"]["count"], run.environment.spheres().size());
}

TEST(HtmlReport, OptionsAreChecked) {
  const BridgeRun empty;  // no spheres, no path: still a page, and cheap
  ReportOptions options;
  options.include_surface = false;
  EXPECT_TRUE(page_data(bridge_report_html(empty, options))["surface"].is_null());
  options = {};
  options.surface_resolution = -1.0;
  EXPECT_THROW(bridge_report_html(empty, options), InputError);
  options = {};
  options.surface_cells = -1;
  EXPECT_THROW(bridge_report_html(empty, options), InputError);
}

TEST(HtmlReport, EmptyRunStillGivesAPage) {
  const BridgeRun empty;
  const std::string html = bridge_report_html(empty);
  EXPECT_NE(html.find("sg-verdict-unsafe"), std::string::npos);
  const nlohmann::json data = page_data(html);
  EXPECT_EQ(data["waypoints"].size(), 0u);
  EXPECT_EQ(data["env_spheres"]["count"], 0);
  EXPECT_NE(joints_svg(empty).find("no solved waypoint"), std::string::npos);
}

TEST(HtmlReport, WritesThePageAndBothPlotsAtomically) {
  TempDir dir("report_write");
  write_bridge_report(plate_run(), dir.path() / "out");
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path() / "out")) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"distances.svg", "joints.svg", "report.html"}));
  for (const char* name : {"joints.svg", "distances.svg"}) {
    const std::string svg = read_file(dir.path() / "out" / name);
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u) << name;
    EXPECT_EQ(count(svg, "</svg>"), 1u) << name;
  }
  EXPECT_EQ(count(read_file(dir.path() / "out" / "joints.svg"), "<path fill=\"none\""), 6u);
  EXPECT_EQ(count(read_file(dir.path() / "out" / "distances.svg"), "<path fill=\"none\""),
            plate_run().spheres.spheres.size() + 2);
}

}  // namespace
}  // namespace sphereguard
