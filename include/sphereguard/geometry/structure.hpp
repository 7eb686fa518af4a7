#pragma once
// A structure: the solid union of boxes (plates, I-beams, decks) and triangle meshes that the robot
// must not touch.
#include <limits>
#include <string>
#include <vector>

#include "sphereguard/geometry/box.hpp"
#include "sphereguard/geometry/point_cloud_solid.hpp"
#include "sphereguard/geometry/triangle_mesh.hpp"

namespace sphereguard {

/// A named triangle-mesh surface of the structure (vertices in W, metres).
struct MeshSolid {
  std::string name;   ///< Label used in outputs and certificates.
  TriangleMesh mesh;  ///< World-frame surface; closed meshes bound a solid, open ones a sheet.
  std::string source = {};  ///< File it was read from (for messages); may be empty.
};

/// The solid structure: the union of its boxes and meshes (the CAD; world frame, metres), plus
/// scanned parts.
struct Structure {
  std::vector<Box> boxes;
  std::vector<MeshSolid> meshes;
  std::vector<PointCloudSolid> clouds;  ///< Scanned surfaces; may be empty.
};

/// I-beam along its local x axis; `bottom_center` is the centre of the bottom flange's bottom face.
struct IBeamSpec {
  std::string name;
  Vec3 bottom_center = Vec3::Zero();  ///< Centre of the bottom face in W (m).
  Mat3 rotation = Mat3::Identity();   ///< R_WI: beam axes in W; local x = length, local z = depth.
  double length = 2.0;                ///< Along local x (m).
  double depth = 0.60;                ///< Overall height, flange to flange (m).
  double flange_width = 0.30;         ///< Along local y (m).
  double flange_thickness = 0.02;     ///< (m)
  double web_thickness = 0.012;       ///< (m)
};

/// Plate: a thin box; `size` spans local x and y, `thickness` local z (m).
struct PlateSpec {
  std::string name;
  Vec3 center = Vec3::Zero();
  Mat3 rotation = Mat3::Identity();
  double size_x = 1.0;
  double size_y = 1.0;
  double thickness = 0.01;
};

/// Appends the three boxes of an I-beam (bottom flange, web, top flange) named "<name>/...".
void add_ibeam(Structure& structure, const IBeamSpec& spec);

/// Appends a plate as one box.
void add_plate(Structure& structure, const PlateSpec& spec);

/// Axis-aligned bounds of the structure in W (boxes and cloud points): {min, max} (m); zero box
/// when empty.
std::pair<Vec3, Vec3> structure_bounds(const Structure& structure);

/// Origin of the index frame of the structure's sphere set (m, W): the centre of its bounds rounded
/// to whole metres, so that float centre offsets stay small at any world coordinates.
Vec3 index_origin(const Structure& structure);

/// Distance from p_W to the union of the structure's boxes (m); 0 inside any box, +inf with no
/// boxes (exact).
double distance_outside_boxes(const Structure& structure, const Vec3& p_W);

/// A named part of a structure and a point's exact distance to it.
struct StructurePart {
  std::string name;  ///< the box, mesh or cloud name; empty when the structure is empty
  double distance = std::numeric_limits<double>::infinity();  ///< m
};

/// For each point (W, m), the part of the structure nearest to it by exact geometry: a box (0
/// inside it), a mesh's surface (MeshDistance) or a cloud's nearest point. Linear in the cloud
/// points: meant for messages and input checks, not for queries.
std::vector<StructurePart> nearest_structure_parts(const Structure& structure,
                                                   const std::vector<Vec3>& points_W);

/// nearest_structure_parts for one point.
StructurePart nearest_structure_part(const Structure& structure, const Vec3& p_W);

}  // namespace sphereguard
