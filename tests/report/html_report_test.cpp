#include "sphereguard/report/html_report.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string_view>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "geometry/mesh_shapes.hpp"
#include "report/report_data.hpp"
#include "report/surface_simplify.hpp"
#include "report/svg_plot.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/job/clearance_groups.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/surface/virtual_surface.hpp"
#include "support/cli_runner.hpp"
#include "support/report_page.hpp"

namespace sphereguard {
namespace {

using testing::decode_floats;
using testing::decode_words;
using testing::page_data;
using testing::read_file;
using testing::TempDir;

// The small test scene: a plate and a straight path that leaves the arm's reach (UNSAFE).
const BridgeRun& plate_run() {
  static const BridgeRun run =
      run_bridge_job(load_scene_file(SPHEREGUARD_TEST_DATA "/report/plate.yaml"), {});
  return run;
}

// The 7-joint URDF arm: one sphere on its base link, one on each moving link.
const BridgeRun& iiwa_run() {
  static const BridgeRun run =
      run_bridge_job(load_scene_file(SPHEREGUARD_TEST_DATA "/arms/iiwa_like.yaml"), {});
  return run;
}

// The plate scene with the covering spheres: several spheres on each link.
const BridgeRun& covering_plate_run() {
  static const BridgeRun run = [] {
    BridgeJobOptions options;
    options.robot_spheres = SphereModel::kCovering;
    return run_bridge_job(load_scene_file(SPHEREGUARD_TEST_DATA "/report/plate.yaml"), options);
  }();
  return run;
}

// The test's own grouping: robot sphere indices per link, for the links after a joint (> 0).
std::map<int, std::vector<std::size_t>> spheres_per_moving_link(const BridgeRun& run) {
  std::map<int, std::vector<std::size_t>> links;
  for (std::size_t i = 0; i < run.spheres.spheres.size(); ++i) {
    if (run.spheres.spheres[i].link > 0) links[run.spheres.spheres[i].link].push_back(i);
  }
  return links;
}

// The smallest d over `columns` and over the solved waypoints, by brute force.
double brute_min(const BridgeRun& run, const std::vector<std::size_t>& columns) {
  double best = INFINITY;
  for (const WaypointResult& w : run.track.waypoints) {
    if (!w.solved) continue;
    for (std::size_t k : columns) best = std::min(best, w.distances.at(k));
  }
  return best;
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

// Expects the page's mesh entry to hold `mesh` exactly: vertices as float32, indices as given.
void expect_mesh_embedded(const nlohmann::json& entry, const MeshSolid& solid) {
  EXPECT_EQ(entry["name"], solid.name);
  EXPECT_EQ(entry["triangles"], solid.mesh.triangles.size());
  EXPECT_FALSE(entry.contains("omitted")) << entry["omitted"];
  const std::vector<float> xyz = decode_floats(entry["positions_f32"]);
  ASSERT_EQ(xyz.size(), 3 * solid.mesh.vertices.size());
  for (std::size_t v = 0; v < solid.mesh.vertices.size(); ++v) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(xyz[3 * v + k], static_cast<float>(solid.mesh.vertices[v][k])) << v;
    }
  }
  const std::vector<std::uint32_t> indices = decode_words(entry["indices_u32"]);
  ASSERT_EQ(indices.size(), 3 * solid.mesh.triangles.size());
  for (std::size_t t = 0; t < solid.mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(indices[3 * t + k], solid.mesh.triangles[t][k]) << t;
  }
}

// Expects the page's cloud entry to hold every `stride`-th point of `cloud`, from the first.
void expect_cloud_embedded(const nlohmann::json& entry, const PointCloudSolid& cloud,
                           std::size_t stride) {
  EXPECT_EQ(entry["name"], cloud.name);
  EXPECT_EQ(entry["points"], cloud.points.size());
  EXPECT_EQ(entry["stride"], stride);
  const std::vector<float> xyz = decode_floats(entry["points_f32"]);
  const std::size_t drawn = stride == 0 ? 0 : (cloud.points.size() + stride - 1) / stride;
  EXPECT_EQ(entry["drawn"], drawn);
  ASSERT_EQ(xyz.size(), 3 * drawn);
  for (std::size_t j = 0; j < drawn; ++j) {
    const Vec3 p_W = cloud.origin_W + cloud.points[j * stride].cast<double>();
    for (int k = 0; k < 3; ++k) EXPECT_EQ(xyz[3 * j + k], static_cast<float>(p_W[k])) << j;
  }
}

// A cloud of n distinct points on a line (m).
PointCloudSolid line_cloud(const std::string& name, std::size_t n) {
  PointCloudSolid cloud;
  cloud.name = name;
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points.emplace_back(0.001f * static_cast<float>(i), 0.5f, -0.25f);
  }
  return cloud;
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

// Corner markers sit at their (fractional) waypoint number under the axis, markers outside 1..n
// are dropped; a level line widens the y range to include it and gets a legend entry; a long
// legend grows the SVG instead of running off it.
TEST(SvgPlot, MarkersLevelsAndALegendThatFits) {
  internal::LinePlot plot;
  plot.series = {{"a", "#000", {0.10, 0.12, 0.20, 0.15}}};
  plot.markers = {{1.0, "A"}, {2.5, "B"}, {4.0, "C"}, {0.5, "early"}, {4.5, "late"}};
  plot.levels = {{-0.05, "Ds 50 mm", "#b91c1c"}};
  plot.cursor = true;
  const std::string svg = internal::line_plot_svg(plot);
  EXPECT_EQ(count(svg, "class=\"sg-marker\""), 3u);
  EXPECT_EQ(count(svg, "class=\"sg-marker-line\""), 3u);
  EXPECT_EQ(svg.find(">early<"), std::string::npos);
  EXPECT_EQ(svg.find(">late<"), std::string::npos);
  // The number in attribute `name` of the first element at or after `from` that has one.
  auto attribute = [](const std::string& text, std::size_t from, const std::string& name) {
    const std::size_t at = text.find(" " + name + "=\"", from) + name.size() + 3;
    return std::stod(text.substr(at, text.find('"', at) - at));
  };
  const double first = attribute(svg, 0, "data-x-first"), last = attribute(svg, 0, "data-x-last");
  const std::size_t b = svg.rfind("<text", svg.find(">B</text>"));
  EXPECT_NEAR(attribute(svg, b, "x"), first + (2.5 - 1.0) / 3.0 * (last - first), 0.06);
  // The level is drawn and labelled, and the y axis now reaches below 0 to it.
  EXPECT_EQ(count(svg, "class=\"sg-level\""), 1u);
  EXPECT_NE(svg.find(">Ds 50 mm</text>"), std::string::npos);
  EXPECT_NE(svg.find(">-0.05</text>"), std::string::npos);
  internal::LinePlot bare = plot;
  bare.levels.clear();
  EXPECT_EQ(internal::line_plot_svg(bare).find(">-0.05</text>"), std::string::npos);  // control
  EXPECT_EQ(attribute(svg, 0, "width"), 720.0);  // a short legend keeps the plot's size
  EXPECT_EQ(attribute(svg, 0, "height"), 380.0);

  internal::LinePlot many;
  for (int k = 0; k < 30; ++k) {
    many.series.push_back({"series " + std::to_string(k), "#000", {1.0, 2.0}});
  }
  const std::string label = "a label much longer than the legend column";
  many.series.back().label = label;
  const std::string big = internal::line_plot_svg(many);
  const double big_height = attribute(big, 0, "height"), big_width = attribute(big, 0, "width");
  EXPECT_GE(big_height, 30 * 18.0);
  EXPECT_GT(big_width, 720.0);
  // Every legend entry lies inside the SVG: the last one's row and the long label's end.
  const std::size_t long_label = big.rfind("<text", big.find(">" + label + "<"));
  EXPECT_LE(attribute(big, long_label, "x") + 6.8 * static_cast<double>(label.size()), big_width);
  EXPECT_LE(attribute(big, long_label, "y"), big_height - 46.0);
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
    EXPECT_NEAR((tip - run.path[w].position).norm(), run.scene.task.options.standoff, 0.006);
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
  // The A-F corners on both plots' x axes, where their arc length falls among the 88 waypoints
  // (spread evenly by arc length from A to F).
  const std::vector<Vec3>& corners = run.scene.task.path.corners;
  const std::vector<std::string> names = {"A", "B", "", "C", "D", "E", "F"};  // scenes/bridge.yaml
  ASSERT_EQ(corners.size(), names.size());
  EXPECT_EQ(run.scene.task.path.corner_labels, names);
  std::vector<double> arc = {0.0};
  for (std::size_t k = 1; k < corners.size(); ++k) {
    arc.push_back(arc.back() + (corners[k] - corners[k - 1]).norm());
  }
  for (const std::string& svg : {joints_svg(run), distances_svg(run)}) {
    EXPECT_EQ(count(svg, "class=\"sg-marker\""), 6u);
    auto number = [&](std::size_t from, const std::string& name) {
      const std::size_t at = svg.find(" " + name + "=\"", from) + name.size() + 3;
      return std::stod(svg.substr(at));
    };
    // Without a cursor the plot area runs from the y-axis line (x1 of the grid) to its right end.
    const std::size_t frame = svg.find("fill=\"none\" stroke=\"#888888\"");
    const std::size_t rect = svg.rfind("<rect", frame);
    const double left = number(rect, "x"), right = left + number(rect, "width");
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const std::string& letter = names[k];
      if (letter.empty()) continue;  // the web / flange junction is not named
      const std::size_t text = svg.rfind("<text", svg.find(">" + letter + "</text>"));
      const double expected = left + arc[k] / arc.back() * (right - left);
      EXPECT_NEAR(number(text, "x"), expected, 0.11 * (right - left) / 87.0 + 0.06) << letter;
    }
  }

  // The frames: one per row of the executed motion (trajectory.csv), planned rows with their
  // motion and their pose. Each planned motion is drawn as its nozzle-tip path: it passes through
  // the tip at every configuration of the plan (forward kinematics here), in small steps.
  const nlohmann::json& frames = data["motion"];
  ASSERT_EQ(frames.size(), run.motion.size());
  ASSERT_EQ(data["planned"].size(), run.planned.size());
  ASSERT_GE(run.planned.size(), 2u);  // the home motions
  KinematicsData kinematics = make_kinematics_data(run.scene.robot.model);
  auto tip = [&](const Eigen::VectorXd& q) {
    forward_kinematics(run.scene.robot.model, q, kinematics);
    return kinematics.X_WT.translation();
  };
  auto point = [](const nlohmann::json& p) {
    return Vec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  };
  int planned_frames = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const MotionRow& row = run.motion[k];
    EXPECT_EQ(frames[k]["kind"], row.kind);
    EXPECT_EQ(frames[k]["waypoint"], row.waypoint);
    EXPECT_EQ(frames[k]["planned"], row.planned);
    if (row.waypoint > 0) continue;
    ASSERT_TRUE(row.q.has_value());
    EXPECT_LT((point(frames[k]["pose"]["tip"]) - tip(*row.q)).norm(), 1e-4) << k;
    planned_frames += std::string(row.kind) == "planned";
  }
  EXPECT_GT(planned_frames, 0);
  for (std::size_t i = 0; i < run.planned.size(); ++i) {
    const MotionPlan& plan = run.planned[i].plan;
    const nlohmann::json& m = data["planned"][i];
    ASSERT_TRUE(plan.solved());
    EXPECT_EQ(m["from"], planned_end_label(run.planned[i].from_waypoint));
    EXPECT_EQ(m["to"], planned_end_label(run.planned[i].to_waypoint));
    const nlohmann::json& path = m["tip_path"];
    ASSERT_GE(path.size(), plan.waypoints.size());
    for (const Eigen::VectorXd& q : plan.waypoints) {
      double nearest = INFINITY;
      for (const nlohmann::json& p : path) nearest = std::min(nearest, (point(p) - tip(q)).norm());
      EXPECT_LT(nearest, 1e-4);
    }
    EXPECT_LT((point(path.front()) - tip(plan.waypoints.front())).norm(), 1e-4);
    EXPECT_LT((point(path.back()) - tip(plan.waypoints.back())).norm(), 1e-4);
    for (std::size_t k = 1; k < path.size(); ++k) {
      EXPECT_LT((point(path[k]) - point(path[k - 1])).norm(), 0.06) << "motion " << i;
    }
  }

  // A planned motion's own page (sphereguard plan): home -> waypoint 1, no path and no plots.
  const Eigen::VectorXd home = run.scene.robot.home;
  const PlanRun plan = run_plan_job(run.scene, home, run.track.waypoints[0].q, {});
  ASSERT_TRUE(plan.plan.solved()) << plan.plan.message;
  const std::string page = plan_report_html(plan);
  EXPECT_NE(page.find("sg-verdict-safe"), std::string::npos);
  EXPECT_NE(page.find("planned motion start -&gt; goal"), std::string::npos);
  EXPECT_EQ(page.find("sg-plot-joints"), std::string::npos);
  const nlohmann::json plan_data = page_data(page);
  EXPECT_EQ(plan_data["waypoints"].size(), 0u);
  EXPECT_EQ(plan_data["motion"].size(), plan.plan.waypoints.size());
  ASSERT_EQ(plan_data["planned"].size(), 1u);
  EXPECT_EQ(plan_data["planned"][0]["from"], "start");
  EXPECT_EQ(plan_data["env_spheres"]["count"], plan.environment.spheres().size());
}

TEST(HtmlReport, MixedSceneEmbedsItsMeshAndBothScans) {
  BridgeRun run;  // the scene only: the structure is what is checked here
  run.scene = load_scene_file(SPHEREGUARD_SOURCE_DIR "/scenes/mixed_example.yaml");
  const Structure& structure = run.scene.structure;
  ASSERT_EQ(structure.meshes.size(), 1u);
  ASSERT_EQ(structure.clouds.size(), 2u);
  const nlohmann::json data = page_data(bridge_report_html(run));
  ASSERT_EQ(data["meshes"].size(), 1u);
  expect_mesh_embedded(data["meshes"][0], structure.meshes[0]);
  // The beam's vertices are in W: its file's origin (the bottom-face centre) sits at y = -0.70.
  const auto [lo, hi] = mesh_bounds(structure.meshes[0].mesh);
  EXPECT_NEAR((lo.y() + hi.y()) / 2, -0.70, 1e-6);
  EXPECT_NEAR(lo.z(), 0.50, 1e-6);
  ASSERT_EQ(data["clouds"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(structure.clouds[i].points.size(), 9834u);  // both fit: every point is drawn
    expect_cloud_embedded(data["clouds"][i], structure.clouds[i], 1);
  }
}

TEST(ReportData, CloudsAreSubsampledWithOneStrideToTheBudget) {
  const std::vector<PointCloudSolid> clouds = {line_cloud("a", 1000), line_cloud("b", 333),
                                               line_cloud("c", 7), line_cloud("empty", 0)};
  // The smallest k with sum ceil(n / k) <= budget, by search from 1.
  auto reference = [&](std::size_t budget) {
    for (std::size_t k = 1; k <= 1000; ++k) {
      std::size_t n = 0;
      for (const PointCloudSolid& c : clouds) n += (c.points.size() + k - 1) / k;
      if (n <= budget) return k;
    }
    return std::size_t{0};
  };
  for (const std::size_t budget :
       {std::size_t{100000}, std::size_t{1340}, std::size_t{1339}, std::size_t{100},
        std::size_t{10}, std::size_t{3}, std::size_t{2}, std::size_t{0}}) {
    BridgeRun run;
    run.scene.structure.clouds = clouds;
    ReportOptions options;
    options.include_surface = false;
    options.cloud_points = budget;
    const nlohmann::json data = internal::viewer_data(run, options);
    const std::size_t stride = reference(budget);
    EXPECT_EQ(internal::cloud_stride(clouds, budget), stride) << budget;
    ASSERT_EQ(data["clouds"].size(), clouds.size());
    std::size_t drawn = 0;
    for (std::size_t i = 0; i < clouds.size(); ++i) {
      expect_cloud_embedded(data["clouds"][i], clouds[i], stride);
      drawn += data["clouds"][i]["drawn"].get<std::size_t>();
    }
    EXPECT_LE(drawn, budget);
    if (budget >= 1340) {
      EXPECT_EQ(drawn, 1340u);
    }
    if (budget == 100) {
      EXPECT_GT(drawn, 90u);  // a common stride wastes little of the budget
    }
  }
  EXPECT_EQ(internal::cloud_stride(clouds, 2), 0u);  // three clouds, two points: none drawn
  EXPECT_EQ(internal::cloud_stride(clouds, 3), 1000u);
}

TEST(ReportData, MeshesOverTheTriangleBudgetAreLeftOutWholeWithANote) {
  BridgeRun run;
  for (int i = 0; i < 3; ++i) {  // 12 triangles each
    run.scene.structure.meshes.push_back(
        {"box" + std::to_string(i), testing::box_mesh(Vec3(i, 0, 0), Vec3(0.1, 0.2, 0.3)), ""});
  }
  TriangleMesh tetra;
  tetra.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  tetra.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  run.scene.structure.meshes.push_back({"tetra", tetra, ""});
  ReportOptions options;
  options.include_surface = false;
  options.mesh_triangles = 30;  // two boxes (24), then 6 left: the third box is out, tetra is in
  const nlohmann::json data = internal::viewer_data(run, options);
  const nlohmann::json& meshes = data["meshes"];
  ASSERT_EQ(meshes.size(), 4u);
  expect_mesh_embedded(meshes[0], run.scene.structure.meshes[0]);
  expect_mesh_embedded(meshes[1], run.scene.structure.meshes[1]);
  expect_mesh_embedded(meshes[3], run.scene.structure.meshes[3]);
  EXPECT_EQ(meshes[2]["name"], "box2");
  EXPECT_EQ(meshes[2]["triangles"], 12);
  EXPECT_FALSE(meshes[2].contains("positions_f32"));
  EXPECT_FALSE(meshes[2].contains("indices_u32"));
  EXPECT_NE(meshes[2]["omitted"].get<std::string>().find("6 of ReportOptions::mesh_triangles"),
            std::string::npos)
      << meshes[2]["omitted"];
  options.mesh_triangles = 0;
  const nlohmann::json none = internal::viewer_data(run, options);  // kept alive for the loop
  for (const nlohmann::json& m : none["meshes"]) {
    EXPECT_TRUE(m.contains("omitted")) << m["name"];
  }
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
  EXPECT_EQ(data["meshes"], nlohmann::json::array());
  EXPECT_EQ(data["clouds"], nlohmann::json::array());
  EXPECT_NE(joints_svg(empty).find("no solved waypoint"), std::string::npos);
}

// The joint plot has one line per joint of the model: 7 for the 7-joint arm, 6 for the Denso.
TEST(HtmlReport, JointPlotHasOneLinePerJoint) {
  const BridgeRun& seven = iiwa_run();
  const std::string svg = joints_svg(seven);
  EXPECT_EQ(count(svg, "<path fill=\"none\""), 7u);
  EXPECT_NE(svg.find("Joint angles q1-q7"), std::string::npos);
  EXPECT_NE(svg.find(">q7<"), std::string::npos);
  EXPECT_EQ(svg.find(">q8<"), std::string::npos);
  EXPECT_EQ(count(joints_svg(plate_run()), ">q7<"), 0u);  // the Denso: q1..q6 only
}

TEST(HtmlReport, WritesThePageAndBothPlotsInTheJobsOutputSet) {
  TempDir dir("report_write");
  OutputSet set(dir.path() / "out");
  add_bridge_outputs(plate_run(), set);
  add_bridge_report(plate_run(), set);
  set.commit();
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path() / "out")) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{".sphereguard.lock", "certificate.json",
                                             "distances.csv", "distances.svg", "env_spheres.csv",
                                             "joints.svg", "report.html", "scene.json",
                                             "summary.json", "trajectory.csv"}));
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

namespace sphereguard {
namespace {

// A model of many spheres: one curve per moving link (the smallest of its spheres, checked against
// brute force at every waypoint), then the flange and the tip; legend, summary table and viewer
// data the same; summary.json and distances.csv still have every sphere.
TEST(HtmlReport, ManySphereModelShowsOneCurvePerMovingLink) {
  const BridgeRun& run = covering_plate_run();
  const std::size_t n = run.spheres.spheres.size();
  const std::map<int, std::vector<std::size_t>> links = spheres_per_moving_link(run);
  ASSERT_GT(n, 20u);
  ASSERT_EQ(links.size(), 5u);  // the covering capsules sit on links 1, 2, 3, 5 and 6
  ASSERT_GT(run.track.solved, 0);

  const std::string svg = distances_svg(run);
  EXPECT_EQ(count(svg, "<path fill=\"none\""), links.size() + 2);
  EXPECT_EQ(count(svg, "stroke-width=\"2.5\""), links.size() + 2);  // legend entries
  EXPECT_EQ(svg.find(">d1 "), std::string::npos);
  EXPECT_NE(svg.find("Smallest clearance per link"), std::string::npos);
  for (const auto& [link, spheres] : links) {
    const std::string label =
        "link" + std::to_string(link) + " (" + std::to_string(spheres.size()) + ")";
    EXPECT_NE(svg.find(">" + label + "</text>"), std::string::npos) << label;
  }
  EXPECT_NE(svg.find(">flange point</text>"), std::string::npos);
  EXPECT_NE(svg.find(">nozzle tip</text>"), std::string::npos);

  const std::vector<ClearanceGroup> groups = clearance_groups(run);
  ASSERT_EQ(groups.size(), links.size() + 2);
  for (const WaypointResult& w : run.track.waypoints) {
    std::size_t g = 0;
    for (const auto& [link, spheres] : links) {
      double best = INFINITY;
      for (std::size_t i : spheres) best = std::min(best, w.distances.at(i));
      if (w.solved) {
        EXPECT_EQ(group_clearance(w, groups[g]), best) << "link " << link;
      } else {
        EXPECT_TRUE(std::isnan(group_clearance(w, groups[g])));
      }
      ++g;
    }
    if (w.solved) {
      EXPECT_EQ(group_clearance(w, groups[g + 1]), w.distances.at(n + 1));
    }
  }

  // summary.json: every sphere's minimum as before, and one entry per link with its minimum.
  const nlohmann::json summary = bridge_summary(run);
  EXPECT_EQ(summary["sphere_model"], "covering");
  EXPECT_EQ(summary["min_clearance_m"].size(), n + 2);
  const nlohmann::json& by_link = summary["min_clearance_by_link"];
  ASSERT_EQ(by_link.size(), links.size());
  std::size_t e = 0;
  for (const auto& [link, spheres] : links) {
    const nlohmann::json& entry = by_link[e++];
    EXPECT_EQ(entry["link"], link);
    EXPECT_EQ(entry["name"], "link" + std::to_string(link));
    EXPECT_EQ(entry["spheres"], spheres.size());
    EXPECT_TRUE(entry["moves"].get<bool>());
    EXPECT_EQ(entry["min_clearance_m"].get<double>(), brute_min(run, spheres));
    const std::string closest = entry["closest"].get<std::string>();
    EXPECT_EQ(summary["min_clearance_m"][closest].get<double>(), brute_min(run, spheres));
  }
  TempDir dir("report_many_spheres");
  write_bridge_outputs(run, dir.path() / "out");
  const std::string csv = read_file(dir.path() / "out" / "distances.csv");
  EXPECT_NE(csv.find(",d" + std::to_string(n + 2) + "\n"), std::string::npos);

  // The page: a summary row per moving link naming its closest sphere, the frame table's groups.
  const std::string html = bridge_report_html(run);
  for (const ClearanceGroup& group : groups) {
    EXPECT_NE(html.find("<th>min " + group.label + "</th>"), std::string::npos) << group.label;
  }
  EXPECT_EQ(html.find("<th>min d1 "), std::string::npos);
  const nlohmann::json data = page_data(html);
  EXPECT_EQ(data["distance_groups"].size(), groups.size());
  EXPECT_EQ(data["distance_labels"].size(), n + 2);
  EXPECT_EQ(data["distance_groups"][0]["columns"].size(), links.begin()->second.size());
}

// Spheres that never move (the base's) are left out of the plot and the table, not the files.
TEST(HtmlReport, SpheresThatNeverMoveAreLeftOutOfTheViewsNotTheFiles) {
  const BridgeRun& run = iiwa_run();
  const std::size_t n = run.spheres.spheres.size();
  std::vector<std::size_t> base;
  for (std::size_t i = 0; i < n; ++i) {
    if (run.spheres.spheres[i].link == 0) base.push_back(i);
  }
  ASSERT_EQ(base.size(), 1u);
  const std::map<int, std::vector<std::size_t>> links = spheres_per_moving_link(run);
  EXPECT_EQ(count(distances_svg(run), "<path fill=\"none\""), links.size() + 2);
  EXPECT_EQ(distances_svg(run).find(">base_link"), std::string::npos);
  EXPECT_NE(distances_svg(run).find(">link_3 (1)</text>"), std::string::npos);

  const nlohmann::json summary = bridge_summary(run);
  EXPECT_EQ(summary["min_clearance_m"].size(), n + 2);
  const nlohmann::json& first = summary["min_clearance_by_link"][0];
  EXPECT_EQ(first["link"], 0);
  EXPECT_EQ(first["name"], "base_link");
  EXPECT_FALSE(first["moves"].get<bool>());
  EXPECT_EQ(first["min_clearance_m"].get<double>(), brute_min(run, base));
  EXPECT_EQ(summary["min_clearance_by_link"].size(), links.size() + 1);

  const std::string html = bridge_report_html(run);
  EXPECT_EQ(html.find("<th>min base_link"), std::string::npos);
  EXPECT_NE(html.find("<th>spheres that never move</th><td>1 "), std::string::npos);
}

// The paper's model keeps the paper's d1..d7; both plots mark the path's corners and the
// distances draw Ds.
TEST(HtmlReport, PaperModelKeepsD1ToD7WithTheDsLineAndTheCorners) {
  const BridgeRun& run = plate_run();
  ASSERT_EQ(run.sphere_model, SphereModel::kPaper);
  const std::string svg = distances_svg(run);
  EXPECT_EQ(count(svg, "<path fill=\"none\""), 7u);
  EXPECT_NE(svg.find("Distances d1-d7"), std::string::npos);
  const char* labels[] = {"d1 shoulder", "d2 elbow",  "d3 forearm",   "d4 nozzle",
                          "d5 wrist",    "d6 flange", "d7 nozzle tip"};
  for (const char* label : labels) {
    EXPECT_NE(svg.find(std::string(">") + label + "</text>"), std::string::npos) << label;
  }
  const std::string html = bridge_report_html(run);
  EXPECT_NE(html.find("<th>min d7 nozzle tip</th>"), std::string::npos);
  EXPECT_EQ(html.find("spheres that never move"), std::string::npos);
  char ds[64];
  std::snprintf(ds, sizeof ds, "<title>Ds %.1f mm</title>", 1e3 * run.certificate.safety);
  EXPECT_EQ(count(svg, "class=\"sg-level\""), 1u);
  EXPECT_NE(svg.find(ds), std::string::npos);
  EXPECT_EQ(count(joints_svg(run), "class=\"sg-level\""), 0u);
  for (const std::string& plot : {svg, joints_svg(run)}) {  // two corners: A at 1, B at the end
    EXPECT_EQ(count(plot, "class=\"sg-marker\""), 2u);
    EXPECT_NE(plot.find(">A</text>"), std::string::npos);
    EXPECT_NE(plot.find(">B</text>"), std::string::npos);
  }
}

}  // namespace
}  // namespace sphereguard
