#pragma once
// What stage extraction and the RDP reduction share inside the library.

#include <glm/vec3.hpp>

#include <cstddef>
#include <vector>

namespace smd::animation::detail {

// The clip's world joint positions (frame-major, `joints` a frame) as one point per frame of
// dimension 3·joints, scaled by 1/√joints so that distances are RMS joint distances (m).
std::vector<double> pose_curve_of(const std::vector<glm::dvec3>& positions, std::size_t joints);

} // namespace smd::animation::detail
