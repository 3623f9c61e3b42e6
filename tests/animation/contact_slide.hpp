#pragma once
// How far a retargeted clip's feet slide where the source's feet are planted (issue 21: foot
// contacts kept after retargeting). Written apart from the library's rule: a source foot is planted
// on a frame when it is within 3 cm of the clip's lowest foot height and slower than 0.25 m/s (both
// for a 1.7 m person, scaled by the source's rest height); over each run of planted frames the target
// foot should move as the source's does, scaled by the hip ratio. The slide is the largest
// horizontal distance between the two motions since the run's first frame.
#include <smd/animation/attachments.hpp>
#include <smd/animation/clip.hpp>
#include <smd/animation/pose.hpp>
#include <smd/animation/skeleton.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace smd::test {

struct ContactSlide {
    std::size_t runs = 0;   // contacts (runs of planted frames, per foot) of at least 3 frames
    double worst = 0.0;     // the largest slide, target units
    double source_worst = 0.0; // the source's own slide over the same runs, scaled by the ratio
};

struct FootedClip {
    const animation::Skeleton* skeleton = nullptr;
    glm::dmat4 placement{1.0};
    const animation::Clip* clip = nullptr;
    std::array<std::size_t, 2> feet{};
};

inline std::vector<std::array<glm::dvec3, 2>> feet_of(const FootedClip& c) {
    std::vector<std::array<glm::dvec3, 2>> out(c.clip->frame_count());
    std::vector<glm::dmat4> world(c.skeleton->size());
    for (std::size_t f = 0; f < out.size(); ++f) {
        animation::forward_kinematics(*c.skeleton, c.clip->frame(f), world, c.placement);
        for (std::size_t l = 0; l < 2; ++l)
            out[f][l] = glm::dvec3(world[c.feet[l]][3]);
    }
    return out;
}

inline ContactSlide contact_slide(const FootedClip& source, const FootedClip& target, double ratio) {
    const auto s = feet_of(source), t = feet_of(target);
    const double size = animation::rest_height(*source.skeleton, source.placement) / 1.7;
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& frame : s)
        for (const glm::dvec3& p : frame)
            lowest = std::min(lowest, p.y);
    const double rate = source.clip->rate_hz;
    ContactSlide out;
    for (std::size_t l = 0; l < 2; ++l) {
        std::vector<bool> planted(s.size());
        for (std::size_t f = 0; f < s.size(); ++f) {
            const std::size_t g = f + 1 < s.size() ? f + 1 : f - 1;
            planted[f] = s[f][l].y <= lowest + 0.03 * size && glm::length(s[g][l] - s[f][l]) * rate <= 0.25 * size;
        }
        for (std::size_t a = 0; a < s.size();) {
            if (!planted[a]) {
                ++a;
                continue;
            }
            std::size_t b = a;
            while (b + 1 < s.size() && planted[b + 1])
                ++b;
            if (b - a >= 2) {
                ++out.runs;
                for (std::size_t f = a; f <= b; ++f) {
                    glm::dvec3 ds = (s[f][l] - s[a][l]) * ratio, dt = t[f][l] - t[a][l];
                    ds.y = dt.y = 0.0;
                    out.worst = std::max(out.worst, glm::length(dt - ds));
                    out.source_worst = std::max(out.source_worst, glm::length(ds));
                }
            }
            a = b + 1;
        }
    }
    return out;
}

} // namespace smd::test
