#pragma once
// De-noising of trajectories (thesis §4.1.1): Laplacian smoothing (the thesis's choice) and a
// third-order Savitzky–Golay filter for positions; sign-consistent orientation smoothing.

#include <smd/track.hpp>

#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace smd {

inline constexpr int kLaplacianIterations = 10;
inline constexpr double kLaplacianLambda = 0.5;

struct LaplacianParams {
    int iterations = kLaplacianIterations;
    double lambda = kLaplacianLambda;  // in (0, 1]: p_i += λ (½(p_{i-1} + p_{i+1}) − p_i) per iteration
};

// End points stay fixed. Throws Error for iterations < 0 or λ outside (0, 1].
std::vector<glm::dvec3> smooth_laplacian(std::span<const glm::dvec3> points, const LaplacianParams& params);
Track smooth_laplacian(const Track& track, const LaplacianParams& params = {});

struct SavitzkyGolayParams {
    int window = 9;  // odd, > order
    int order = 3;
};

// Least-squares polynomial of `order` over a centred window of `window` samples (uniform spacing
// assumed). Near the ends the polynomial fitted to the first / last window is evaluated instead;
// the two end points themselves stay fixed. Tracks shorter than the window are returned unchanged.
std::vector<glm::dvec3> smooth_savitzky_golay(std::span<const glm::dvec3> points, const SavitzkyGolayParams& params);
Track smooth_savitzky_golay(const Track& track, const SavitzkyGolayParams& params = {});

// Flips quaternion signs so consecutive samples lie in the same hemisphere (q and −q are one rotation).
void make_sign_consistent(std::vector<Sample>& samples);

// Laplacian smoothing of orientations on sign-consistent quaternions, renormalized; ends fixed.
Track smooth_orientations(const Track& track, const LaplacianParams& params = {});

} // namespace smd
