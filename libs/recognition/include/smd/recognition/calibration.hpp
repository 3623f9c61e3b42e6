#pragma once
// Per-user calibration of the Segmenter's thresholds (thesis §4.2.2) and its smd-profile/1 file
// (docs/formats.md#calibration-profile--smd-profile1-profilejson). Decisions:
// docs/decisions.md#422-tokenization
//
// A gesture's moving part is its samples at ≥ `moving_fraction` of its 90th-percentile speed; the
// still floor is `floor_fraction` of the slow gesture's robust minimum because it must sit below the
// slowest intended motion, not on it, or the calibration gesture itself would read as half still.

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
