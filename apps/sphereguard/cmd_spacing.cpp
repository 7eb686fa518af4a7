// `sphereguard spacing`: the safe spacing rule, and sphere counts of each layout for a face.
#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/world_range.hpp"
#include "sphereguard/spherize/face_lattice.hpp"
#include "sphereguard/spherize/spacing.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sphereguard::cli {

namespace {

struct SpacingArgs {
  double env_radius = 0.02, robot_radius = 0.044, safety = 0.006;
  std::vector<double> face;
  bool json = false, no_unit_check = false;
};

struct LayoutRow {
  const char* name;
  Layout layout;
  double spacing;
  bool paper;
};

int run_spacing(const SpacingArgs& args) {
  require_sphere_size(args.env_radius, "--env-radius");
  require_sphere_size(args.robot_radius, "--robot-radius");
  require_sphere_size(args.safety, "--safety");
  if (!args.no_unit_check) {
    const std::string allow = "To use it as given, pass --no-unit-check.";
    require_plausible_radius(args.env_radius, "--env-radius", allow);
    require_plausible_radius(args.robot_radius, "--robot-radius", allow);
    require_plausible_radius(args.safety, "--safety", allow);
  }
  const SpacingRule rule = spacing_rule(args.env_radius, args.robot_radius, args.safety);
  nlohmann::json out = {{"env_radius", rule.env_radius},  {"robot_radius", rule.robot_radius},
                        {"safety_distance", rule.safety}, {"s", rule.s},
                        {"line_spacing", rule.line},      {"square_spacing", rule.square},
                        {"hex_spacing", rule.hex}};
  if (!args.json) {
    std::printf("spacing rule for R = %.4f m, r = %.4f m, Ds = %.4f m\n", rule.env_radius,
                rule.robot_radius, rule.safety);
    std::printf("  s = sqrt((R+r)^2 - (r+Ds)^2)      %.5f m\n", rule.s);
    std::printf("  line (edges, the paper's Eq. 1)   %.4f m  (2 s)\n", rule.line);
    std::printf("  square grid on faces              %.4f m  (sqrt(2) s)\n", rule.square);
    std::printf("  hexagonal lattice on faces        %.4f m  (sqrt(3) s)\n", rule.hex);
  }
  if (!args.face.empty()) {
    const double lu = args.face[0], lv = args.face[1];
    // The square grid at sqrt(2) s is the densest layout printed: bound its count up front.
    const double estimate = (lu / rule.square + 2.0) * (lv / rule.square + 2.0);
    if (estimate > kDefaultMaxSpheres) {
      throw InputError("--face: " + std::to_string(lu) + " x " + std::to_string(lv) +
                       " m needs about " + std::to_string(estimate) +
                       " spheres, more than the limit of 5e7: in millimetres? (m expected)");
    }
    // The paper's Eq. 3 lays a square grid at its line spacing d: unsafe, shown for comparison.
    const LayoutRow rows[3] = {{"paper Eq. 3 (square at d = 2s)", Layout::kSquare, rule.line, true},
                               {"square (sqrt(2) s)", Layout::kSquare, rule.square, false},
                               {"hexagonal (sqrt(3) s)", Layout::kHex, rule.hex, false}};
    nlohmann::json face = nlohmann::json::array();
    if (!args.json) {
      std::printf("face %.3f x %.3f m (closed lattice, edges and corners included):\n", lu, lv);
      std::printf("  %-32s %9s %8s %11s %12s\n", "layout", "spacing_m", "spheres", "covering_m",
                  "clearance_mm");
    }
    for (const LayoutRow& row : rows) {
      // The paper's grid is laid at its spacing; ours are fitted to the face (as spherize does).
      const FaceLattice lattice = row.paper
                                      ? make_face_lattice(lu, lv, row.layout, row.spacing)
                                      : fit_face_lattice(lu, lv, row.layout, rule.s * (1.0 - 1e-3));
      double covering = 0.0;
      for (const auto& t : lattice.triangles) {
        covering =
            std::max(covering, triangle_covering_radius(lattice.points[t[0]], lattice.points[t[1]],
                                                        lattice.points[t[2]]));
      }
      const double clearance = guaranteed_clearance(rule.env_radius, rule.robot_radius, covering);
      face.push_back({{"layout", row.name},
                      {"spacing", row.spacing},
                      {"spheres", lattice.points.size()},
                      {"covering_radius", covering},
                      {"guaranteed_clearance", clearance},
                      {"safe", clearance >= rule.safety - 1e-12}});
      if (!args.json) {
        std::printf("  %-32s %9.4f %8zu %11.5f %12.2f %s\n", row.name, row.spacing,
                    lattice.points.size(), covering, 1e3 * clearance,
                    clearance >= rule.safety - 1e-12 ? "safe" : "UNSAFE");
      }
    }
    out["face"] = {{"size", {lu, lv}}, {"layouts", face}};
  }
  if (args.json) std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

Command add_spacing_command(CLI::App& parent) {
  auto args = std::make_shared<SpacingArgs>();
  CLI::App* app = parent.add_subcommand(
      "spacing",
      "Print the largest safe sphere spacings (line, square, hexagonal) for R, r and Ds.");
  app->add_option("--env-radius", args->env_radius, "environment sphere radius R (m)")
      ->capture_default_str();
  app->add_option("--robot-radius", args->robot_radius, "smallest robot sphere radius r (m)")
      ->capture_default_str();
  app->add_option("--safety", args->safety, "safety distance Ds to guarantee (m)")
      ->capture_default_str();
  app->add_option("--face", args->face, "face size L1 L2 (m): print sphere counts of each layout")
      ->expected(2);
  app->add_flag("--no-unit-check", args->no_unit_check,
                "accept R, r or Ds above 1 m (refused by default as a likely unit mistake)");
  app->add_flag("--json", args->json,
                "print JSON (keys s, line_spacing, square_spacing, hex_spacing)");
  return {app, [args] {
            if (!args->face.empty()) {
              for (double v : args->face) {
                require_positive(v, "--face");
                require_extent(v, "--face");
              }
            }
            return run_spacing(*args);
          }};
}

}  // namespace sphereguard::cli
