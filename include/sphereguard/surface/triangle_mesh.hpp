#pragma once
// TriangleMesh moved to the geometry module (structures hold meshes); this header forwards to it.
#include "sphereguard/geometry/triangle_mesh.hpp"
