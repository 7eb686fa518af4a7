#include "report/report_data.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "report/surface_simplify.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/io/scene_json.hpp"
#include "sphereguard/job/clearance_groups.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/surface/virtual_surface.hpp"

namespace sphereguard::internal {

namespace {

constexpr double kDeg = 180.0 / M_PI;

// 0.01 mm is far below anything the view can show, and keeps the JSON short.
double round5(double v) {
  return std::round(v * 1e5) / 1e5;
}

nlohmann::json vec(const Vec3& v) {
  return {round5(v.x()), round5(v.y()), round5(v.z())};
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(round5(v)) : nlohmann::json(nullptr);
}

void append_le32(std::string& bytes, std::uint32_t word) {
  for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<char>((word >> (8 * k)) & 0xffu));
}

// Vertex positions x, y, z (m, the mesh's frame) as float32.
std::vector<float> mesh_positions(const TriangleMesh& mesh) {
  std::vector<float> xyz;
  xyz.reserve(3 * mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) {
    for (int k = 0; k < 3; ++k) xyz.push_back(static_cast<float>(p[k]));
  }
  return xyz;
}

// Triangle vertex indices, three a triangle.
std::vector<std::uint32_t> mesh_indices(const TriangleMesh& mesh) {
  std::vector<std::uint32_t> indices;
  indices.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
  return indices;
}

// The robot drawn at one waypoint: the skeleton (each joint frame's origin, then along its z axis
// by the z offset of X_JL (d for a DH joint), then to the next link origin (along the common normal
// by a for a DH joint)), the joint axes, the nozzle and the sphere centres. null when the waypoint
// has no usable joint vector.
nlohmann::json robot_pose(const ReportWorld& world, const Eigen::VectorXd& q, KinematicsData& data,
                          std::vector<Vec3>& centres) {
  const RobotModel& model = world.scene.robot.model;
  if (q.size() != model.num_joints() || !q.allFinite()) return nullptr;
  forward_kinematics(model, q, data);
  sphere_centres(world.spheres, data, centres);
  nlohmann::json skeleton = nlohmann::json::array();
  nlohmann::json joints = nlohmann::json::array();
  Vec3 last = data.X_WL[0].translation();
  skeleton.push_back(vec(last));
  auto add = [&](const Vec3& p) {
    if ((p - last).norm() > 1e-6) {
      skeleton.push_back(vec(p));
      last = p;
    }
  };
  for (int k = 1; k <= model.num_joints(); ++k) {
    const Eigen::Isometry3d& X = data.X_WJ[k - 1];
    const Vec3 axis = X.linear().col(2);
    joints.push_back({{"position", vec(X.translation())}, {"axis", vec(axis)}});
    add(X.translation());
    add(X.translation() + model.joints[k - 1].X_JL.translation().z() * axis);
    add(data.X_WL[k].translation());
  }
  nlohmann::json spheres = nlohmann::json::array();
  for (const Vec3& c : centres) spheres.push_back(vec(c));
  return {{"skeleton", skeleton},
          {"joints", joints},
          {"flange", vec(data.X_WL.back().translation())},
          {"tip", vec(data.X_WT.translation())},
          {"nozzle_axis", vec(data.X_WT.linear().col(2))},
          {"spheres", spheres}};
}

nlohmann::json surface_json(const SphereIndex& environment, const ReportOptions& options) {
  const SphereSet& spheres = environment.spheres();
  if (!options.include_surface || spheres.empty()) return nullptr;
  VirtualSurfaceOptions surface;
  surface.resolution =
      options.surface_resolution > 0.0 ? options.surface_resolution : 0.6 * spheres.radius();
  TriangleMesh full, mesh;
  try {
    full = virtual_surface_mesh(spheres, surface);
    mesh = options.surface_cells > 0 ? cluster_on_spheres(full, environment, options.surface_cells)
                                     : full;
  } catch (const InputError& error) {
    // The report is written for every run: a surface too large to sample is left out, saying why.
    return {{"omitted", error.what()}};
  }
  return {{"resolution", surface.resolution},
          {"cells_per_edge", options.surface_cells},
          {"extracted_triangles", full.triangles.size()},
          {"triangles", mesh.triangles.size()},
          {"vertex_count", mesh.vertices.size()},
          {"vertices_f32", base64_float32(mesh_positions(mesh))},
          {"indices_u32", base64_uint32(mesh_indices(mesh))}};
}

// The structure meshes (vertices in W, m): each embedded whole while its triangles fit in what is
// left of `budget` triangles, else named and counted with a note saying why it is left out.
nlohmann::json meshes_json(const std::vector<MeshSolid>& meshes, std::size_t budget) {
  nlohmann::json out = nlohmann::json::array();
  for (const MeshSolid& solid : meshes) {
    const TriangleMesh& mesh = solid.mesh;
    nlohmann::json entry = {{"name", solid.name},
                            {"triangles", mesh.triangles.size()},
                            {"vertex_count", mesh.vertices.size()}};
    if (mesh.triangles.size() > budget) {
      entry["omitted"] = std::to_string(mesh.triangles.size()) +
                         " triangles, more than the report's mesh budget has left (" +
                         std::to_string(budget) + " of ReportOptions::mesh_triangles)";
    } else {
      budget -= mesh.triangles.size();
      entry["positions_f32"] = base64_float32(mesh_positions(mesh));
      entry["indices_u32"] = base64_uint32(mesh_indices(mesh));
    }
    out.push_back(std::move(entry));
  }
  return out;
}

// The scanned clouds (points in W, m), each subsampled to every k-th point (cloud_stride).
nlohmann::json clouds_json(const std::vector<PointCloudSolid>& clouds, std::size_t budget) {
  const std::size_t stride = cloud_stride(clouds, budget);
  nlohmann::json out = nlohmann::json::array();
  for (const PointCloudSolid& cloud : clouds) {
    std::vector<float> xyz;
    if (stride > 0) {
      xyz.reserve(3 * ((cloud.points.size() + stride - 1) / stride));
      for (std::size_t i = 0; i < cloud.points.size(); i += stride) {
        const Vec3 p_W = cloud.origin_W + cloud.points[i].cast<double>();
        xyz.insert(xyz.end(), p_W.data(), p_W.data() + 3);
      }
    }
    out.push_back({{"name", cloud.name},
                   {"points", cloud.points.size()},
                   {"drawn", xyz.size() / 3},
                   {"stride", stride},
                   {"points_f32", base64_float32(xyz)}});
  }
  return out;
}

nlohmann::json degrees(const Eigen::VectorXd& q) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index j = 0; j < q.size(); ++j) out.push_back(number_or_null(q[j] * kDeg));
  return out;
}

// The nozzle tip (W, m) along the straight joint-space segments between consecutive
// configurations, sampled at most every 2 deg of the largest joint motion, ends included.
nlohmann::json tip_path(const RobotModel& model, const std::vector<Eigen::VectorXd>& q,
                        KinematicsData& data) {
  constexpr double kStep = 2.0 / kDeg;
  nlohmann::json out = nlohmann::json::array();
  auto add = [&](const Eigen::VectorXd& c) {
    forward_kinematics(model, c, data);
    out.push_back(vec(data.X_WT.translation()));
  };
  if (!q.empty()) add(q[0]);
  for (std::size_t k = 1; k < q.size(); ++k) {
    const Eigen::VectorXd dq = q[k] - q[k - 1];
    const int pieces = std::max(1, static_cast<int>(std::ceil(dq.cwiseAbs().maxCoeff() / kStep)));
    for (int i = 1; i <= pieces; ++i) add(q[k - 1] + dq * (static_cast<double>(i) / pieces));
  }
  return out;
}

}  // namespace

std::string base64_encode(const void* data, std::size_t bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* in = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes; i += 3) {
    const std::uint32_t w = (in[i] << 16) | (in[i + 1] << 8) | in[i + 2];
    out += kAlphabet[(w >> 18) & 63];
    out += kAlphabet[(w >> 12) & 63];
    out += kAlphabet[(w >> 6) & 63];
    out += kAlphabet[w & 63];
  }
  if (i < bytes) {
    const bool two = i + 1 < bytes;
    const std::uint32_t w = (in[i] << 16) | (two ? in[i + 1] << 8 : 0);
    out += kAlphabet[(w >> 18) & 63];
    out += kAlphabet[(w >> 12) & 63];
    out += two ? kAlphabet[(w >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string base64_float32(const std::vector<float>& values) {
  std::string bytes;
  bytes.reserve(4 * values.size());
  for (float v : values) append_le32(bytes, std::bit_cast<std::uint32_t>(v));
  return base64_encode(bytes.data(), bytes.size());
}

std::string base64_uint32(const std::vector<std::uint32_t>& values) {
  std::string bytes;
  bytes.reserve(4 * values.size());
  for (std::uint32_t v : values) append_le32(bytes, v);
  return base64_encode(bytes.data(), bytes.size());
}

std::size_t cloud_stride(const std::vector<PointCloudSolid>& clouds, std::size_t budget) {
  std::size_t total = 0, nonempty = 0, largest = 0;
  for (const PointCloudSolid& cloud : clouds) {
    total += cloud.points.size();
    nonempty += !cloud.points.empty();
    largest = std::max(largest, cloud.points.size());
  }
  if (total <= budget) return 1;
  if (budget < nonempty) return 0;  // every k keeps a cloud's first point
  const auto drawn = [&](std::size_t k) {
    std::size_t n = 0;
    for (const PointCloudSolid& cloud : clouds) n += (cloud.points.size() + k - 1) / k;
    return n;
  };
  // drawn(k) falls with k and is at least total / k; k = largest draws `nonempty`, which fits.
  std::size_t lo = (total + budget - 1) / budget, hi = largest;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (drawn(mid) <= budget) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  return lo;
}

nlohmann::json motion_tip_paths(const ReportWorld& world, const std::vector<MotionRow>& rows) {
  const RobotModel& model = world.scene.robot.model;
  KinematicsData kinematics = make_kinematics_data(model);
  nlohmann::json out = nlohmann::json::array();
  std::vector<Eigen::VectorXd> piece;
  const auto end_piece = [&] {
    if (!piece.empty()) out.push_back(tip_path(model, piece, kinematics));
    piece.clear();
  };
  for (const MotionRow& row : rows) {
    if (row.q && row.q->size() == model.num_joints() && row.q->allFinite()) {
      piece.push_back(*row.q);
    } else {
      end_piece();
    }
  }
  end_piece();
  return out;
}

std::vector<std::string> distance_labels(const BridgeRun& run) {
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < run.spheres.spheres.size() + 2; ++k) {
    labels.push_back("d" + std::to_string(k + 1) + " " + distance_column_name(run, k));
  }
  return labels;
}

nlohmann::json distance_groups(const BridgeRun& run) {
  nlohmann::json out = nlohmann::json::array();
  for (const ClearanceGroup& g : clearance_groups(run)) {
    out.push_back({{"label", g.label}, {"link", g.link}, {"columns", g.columns}});
  }
  return out;
}

nlohmann::json world_data(const ReportWorld& world, const ReportOptions& options) {
  if (!std::isfinite(options.surface_resolution) || options.surface_resolution < 0.0) {
    throw InputError("report: surface_resolution must be finite and >= 0 m, got " +
                     std::to_string(options.surface_resolution));
  }
  if (options.surface_cells < 0) {
    throw InputError("report: surface_cells must be >= 0, got " +
                     std::to_string(options.surface_cells));
  }
  const SphereSet& env = world.environment.spheres();
  std::vector<float> centres;
  centres.reserve(3 * env.size());
  for (std::size_t i = 0; i < env.size(); ++i) {
    const Vec3 c_W = env.center(i);  // the viewer draws in W (float32)
    centres.push_back(static_cast<float>(c_W.x()));
    centres.push_back(static_cast<float>(c_W.y()));
    centres.push_back(static_cast<float>(c_W.z()));
  }
  const RobotModel& model = world.scene.robot.model;
  nlohmann::json robot_spheres = nlohmann::json::array();
  for (const RobotSphere& s : world.spheres.spheres) {
    robot_spheres.push_back({{"name", s.name}, {"link", s.link}, {"radius", s.radius}});
  }
  const Structure& structure = world.scene.structure;
  return {{"format", 1},
          {"source", world.scene.source},
          {"boxes", structure_to_json(structure)["boxes"]},
          {"meshes", meshes_json(structure.meshes, options.mesh_triangles)},
          {"clouds", clouds_json(structure.clouds, options.cloud_points)},
          {"env_spheres",
           {{"radius", env.radius()},
            {"count", env.size()},
            {"safety_distance", world.certificate.safety},
            {"centers_f32", base64_float32(centres)}}},
          {"surface", surface_json(world.environment, options)},
          {"robot",
           {{"name", model.name},
            {"joints", model.num_joints()},
            {"base", vec(model.X_WB.translation())},
            {"spheres", robot_spheres}}}};
}

void add_motion_data(const ReportWorld& world, const std::vector<MotionRow>& rows,
                     const std::vector<ReportMotion>& motions, nlohmann::json& data) {
  const RobotModel& model = world.scene.robot.model;
  KinematicsData kinematics = make_kinematics_data(model);
  std::vector<Vec3> centres;
  nlohmann::json frames = nlohmann::json::array();
  for (const MotionRow& row : rows) {
    nlohmann::json frame = {{"kind", row.kind},
                            {"waypoint", row.waypoint},
                            {"t_s", row.q ? number_or_null(row.t_s) : nlohmann::json(nullptr)},
                            {"planned", row.planned}};
    if (row.waypoint == 0) {  // a waypoint row's pose is its waypoint's
      frame["q_deg"] = row.q ? degrees(*row.q) : nlohmann::json::array();
      frame["pose"] = row.q ? robot_pose(world, *row.q, kinematics, centres) : nullptr;
    }
    frames.push_back(std::move(frame));
  }
  nlohmann::json planned = nlohmann::json::array();
  for (const ReportMotion& m : motions) {
    const MotionPlan& plan = *m.plan;
    const double clearance = plan_min_clearance(plan);
    planned.push_back({{"from", m.from},
                       {"to", m.to},
                       {"status", to_string(plan.status)},
                       {"solved", plan.solved()},
                       {"message", plan.message},
                       {"configurations", plan.waypoints.size()},
                       {"min_clearance_m", number_or_null(clearance)},
                       {"tip_path", tip_path(model, plan.waypoints, kinematics)}});
  }
  data["motion"] = std::move(frames);
  data["planned"] = std::move(planned);
}

nlohmann::json viewer_data(const BridgeRun& run, const ReportOptions& options) {
  const ReportWorld world{run.scene, run.spheres, run.environment, run.certificate};
  nlohmann::json out = world_data(world, options);
  KinematicsData data = make_kinematics_data(run.scene.robot.model);
  std::vector<Vec3> sphere_centres_W;
  nlohmann::json waypoints = nlohmann::json::array();
  for (std::size_t w = 0; w < run.path.size(); ++w) {
    const Waypoint& target = run.path[w];
    nlohmann::json entry = {{"index", w + 1},
                            {"target", vec(target.position)},
                            {"normal", vec(target.normal)},
                            {"arc_length", round5(target.arc_length)}};
    const WaypointResult* result =
        w < run.track.waypoints.size() ? &run.track.waypoints[w] : nullptr;
    entry["solved"] = result != nullptr && result->solved;
    entry["failure"] = result == nullptr ? "not tracked" : result->failure;
    nlohmann::json q_deg = nlohmann::json::array();
    nlohmann::json d = nlohmann::json::array();
    if (result != nullptr) {
      q_deg = degrees(result->q);
      for (double v : result->distances) d.push_back(number_or_null(v));
      entry["pose"] = robot_pose(world, result->q, data, sphere_centres_W);
      entry["attempts"] = result->attempts;
    } else {
      entry["pose"] = nullptr;
    }
    entry["q_deg"] = q_deg;
    entry["d"] = d;
    waypoints.push_back(entry);
  }
  nlohmann::json segments = nlohmann::json::array();
  for (const SegmentResult& s : run.track.segments) {
    segments.push_back({{"checked", s.checked},
                        {"certified", s.certified},
                        {"max_joint_step_deg", round5(s.max_joint_step * kDeg)},
                        {"intermediate_points", s.intermediate_points}});
  }
  out["verdict"] = bridge_verdict(run);
  out["safe"] = bridge_safe(run);
  out["summary"] = bridge_summary(run);
  out["scan_regions"] = out["summary"]["scan_regions"];
  out["task"] = {{"standoff", run.scene.task.options.standoff},
                 {"cone_deg", run.scene.task.options.cone * kDeg}};
  out["distance_labels"] = distance_labels(run);
  out["distance_groups"] = distance_groups(run);
  out["waypoints"] = waypoints;
  out["segments"] = segments;
  // Every frame of the executed motion; a run without one steps through its waypoints.
  std::vector<MotionRow> rows = run.motion;
  if (rows.empty()) {
    for (std::size_t w = 0; w < run.path.size(); ++w) {
      rows.push_back({std::nullopt, "waypoint", static_cast<int>(w + 1)});
    }
  }
  std::vector<ReportMotion> motions;
  for (const PlannedMotion& m : run.planned) {
    motions.push_back(
        {planned_end_label(m.from_waypoint), planned_end_label(m.to_waypoint), &m.plan});
  }
  add_motion_data(world, rows, motions, out);
  return out;
}

nlohmann::json replan_viewer_data(const ReplanResult& result, const ReportOptions& options) {
  const BridgeRun& run = result.run;
  nlohmann::json out = viewer_data(run, options);
  const ReportWorld world{run.scene, run.spheres, run.environment, run.certificate};
  const std::vector<std::uint32_t> added(result.changes.added.begin(), result.changes.added.end());
  out["replan"] = {{"changes", replan_json(result)},
                   {"added_u32", base64_uint32(added)},
                   {"old_tip_paths", motion_tip_paths(world, result.old_motion)},
                   {"new_tip_paths", motion_tip_paths(world, run.motion)}};
  return out;
}

nlohmann::json plan_viewer_data(const PlanRun& run, const ReportOptions& options) {
  const ReportWorld world{run.scene, run.spheres, run.environment, run.certificate};
  nlohmann::json out = world_data(world, options);
  out["verdict"] = plan_verdict(run);
  out["safe"] = run.plan.solved();
  out["summary"] = nullptr;
  out["task"] = nullptr;
  out["distance_labels"] = nlohmann::json::array();
  out["distance_groups"] = nlohmann::json::array();
  out["waypoints"] = nlohmann::json::array();
  out["segments"] = nlohmann::json::array();
  add_motion_data(world, run.motion, {{"start", "goal", &run.plan}}, out);
  return out;
}

}  // namespace sphereguard::internal
