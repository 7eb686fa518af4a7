// Fuzzes the URDF reader (urdfdom plus the base..tip chain): any input either gives a robot or
// throws InputError, nothing else. The chain is always base_link..tip (the seeds use those names).
#include <cstddef>
#include <cstdint>
#include <string>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/urdf_robot.hpp"
#include "sphereguard/robot/geometry_spheres.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sphereguard::UrdfRobot robot =
        sphereguard::parse_urdf_robot(text, "fuzz.urdf", "base_link", "tip");
    std::vector<std::string> warnings;
    (void)sphereguard::collision_sphere_elements(robot.collisions, warnings);
  } catch (const sphereguard::InputError&) {
  }
  return 0;
}
