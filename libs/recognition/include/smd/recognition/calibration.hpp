#pragma once
// Per-user calibration of the Segmenter's thresholds (thesis §4.2.2) and its profile file.
//
// The thesis asks the user for a minimal translation-only gesture and a minimal rotation-only gesture
// and sets θ = min_i ‖v_i‖ / min_j ‖ω_j‖, and for a gesture at their minimal speed to set
// ε = min_i ‖(v_i, ω_i)‖². We read "min" as a low percentile (`low_quantile`, 10 %) of the gesture's
// moving part (samples at ≥ `moving_fraction` of the gesture's 90th-percentile speed): the literal
// minimum of noisy samples is a single sample — a sensor glitch, the turning point of a wobble, the
// start of the gesture — and would put ρ or the floor anywhere, while a low percentile is what the
// user sustains. The minimal-speed gesture may be a translation or a rotation: its speed is measured
// as max(|v|, ρ|ω|) (ρ converts rad to m, as in the classification); still_floor_speed is
// `floor_fraction` (½) of its robust minimum — the floor must sit below the slowest intended motion,
// not on it, or the calibration gesture itself would read as half still — and
// still_floor_angular = still_floor_speed / ρ.
//
// Profile file, format "smd-profile/1":
//   { "format": "smd-profile/1", "user": "ana", "rate_hz": 90, "rho": 0.3,
//     "still_floor_speed": 0.01, "still_floor_angular": 0.033, "still_relative": 0.1 }
// All members but "user" are required; unknown members are errors (a mistyped threshold must not be
// silently replaced by its default).

#include <smd/recognition/segmenter.hpp>
#include <smd/track.hpp>

#include <string>
#include <string_view>

namespace smd::recognition {

inline constexpr std::string_view kProfileFormat = "smd-profile/1";

struct Profile {
    std::string user;
    double rate_hz = 90.0;  // device rate the gestures were recorded at
    double rho = kDefaultRho;
    double still_floor_speed = kDefaultStillFloorSpeed;
    double still_floor_angular = kDefaultStillFloorAngular;
    double still_relative = kDefaultStillRelative;
    friend bool operator==(const Profile&, const Profile&) = default;
};

inline constexpr double kDefaultMovingFraction = 0.25;
inline constexpr double kDefaultLowQuantile = 0.10;
inline constexpr double kDefaultFloorFraction = 0.5;

struct CalibrationOptions {
    double moving_fraction = kDefaultMovingFraction;  // of the gesture's 90th-percentile speed
    double low_quantile = kDefaultLowQuantile;        // the robust "min"
    double floor_fraction = kDefaultFloorFraction;    // still floor = this × the slow gesture's robust min
    bool smooth = false;                              // measure on Laplacian-smoothed positions,
    LaplacianParams smoothing;                        // as the Segmenter will see them
    std::string user;
};

// Throws smd::Error naming the gesture (its track id) when it is too short (< 3 samples), its time
// does not increase, or it does not move; and for a non-positive rate.
Profile calibrate(const Track& translation_gesture, const Track& rotation_gesture, const Track& slow_gesture,
                  double rate_hz, const CalibrationOptions& options = {});

std::string format_profile(const Profile& profile);
// Throws smd::Error located in `source` (line and column for JSON syntax, the member otherwise).
Profile parse_profile(std::string_view text, const std::string& source);
Profile read_profile(const std::string& path);                    // smd::read_text + parse_profile
void write_profile(const Profile& profile, const std::string& path); // atomic

// The Segmenter settings a profile sets; the others are taken from `base`.
SegmenterParams params_from(const Profile& profile, SegmenterParams base = {});

} // namespace smd::recognition
