// Calibration of the Segmenter, thesis §4.2.2: θ from a minimal translation-only and a minimal
// rotation-only gesture (θ = min‖v‖ / min‖ω‖), the stillness floor from a gesture at the user's
// minimal speed (ε = min‖(v, ω)‖²), with the minima read as low percentiles of the gestures' moving
// parts. Also the profile file, format smd-profile/1, that `smd-recognize calibrate` writes and
// `--profile` reads. Decisions: docs/decisions.md#422-tokenization
#include <smd/recognition/calibration.hpp>

#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/moving_frame.hpp>

#include <smd/internal/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <glm/geometric.hpp>

namespace smd::recognition {

namespace {

using json::Json;

// Value at quantile q of `values` (nearest rank), which it reorders.
double quantile(std::vector<double>& values, double q) {
    const auto n = values.size();
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n)));
    const std::size_t k = std::clamp<std::size_t>(rank, 1, n) - 1;
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
    return values[k];
}

[[noreturn]] void gesture_error(const std::string& role, const Track& gesture, const std::string& message) {
    throw Error(Location{{}, {}, {}, role + " gesture (track '" + gesture.id + "')"}, message);
}

// The robust minimum of a gesture's speeds: the low quantile of the samples at or above
// moving_fraction × the 90th percentile (its peak, ignoring a few glitches).
double robust_min_speed(const std::vector<double>& speeds, const std::string& role, const Track& gesture,
                        const CalibrationOptions& options) {
    std::vector<double> sorted = speeds;
    const double peak = quantile(sorted, 0.9);
    if (!(peak > 0.0) || !std::isfinite(peak)) gesture_error(role, gesture, "the gesture does not move");
    std::vector<double> moving;
    for (double s : speeds)
        if (s >= options.moving_fraction * peak) moving.push_back(s);
    return quantile(moving, options.low_quantile);
}

struct Speeds {
    std::vector<double> linear;
    std::vector<double> angular;
};

Speeds gesture_speeds(const std::string& role, const Track& gesture, const CalibrationOptions& options) {
    if (gesture.size() < 3)
        gesture_error(role, gesture, "needs at least 3 samples, has " + std::to_string(gesture.size()));
    const Track smoothed = options.smooth ? smooth_laplacian(gesture, options.smoothing) : Track{};
    const Track& measured = options.smooth ? smoothed : gesture;
    const auto v = local_linear_velocity(measured);
    const auto w = local_angular_velocity(measured);
    Speeds out;
    // Sample 0 repeats sample 1 (moving_frame convention): skip it so it is not counted twice.
    for (std::size_t i = 1; i < v.size(); ++i) {
        out.linear.push_back(glm::length(v[i]));
        out.angular.push_back(glm::length(w[i]));
    }
    return out;
}

void check_options(double rate_hz, const CalibrationOptions& options) {
    if (!(std::isfinite(rate_hz) && rate_hz > 0.0))
        throw Error("calibration: rate_hz must be positive, got " + std::to_string(rate_hz));
    if (!(options.moving_fraction >= 0.0 && options.moving_fraction <= 1.0))
        throw Error("calibration: moving_fraction must be in [0, 1], got " + std::to_string(options.moving_fraction));
    if (!(options.low_quantile > 0.0 && options.low_quantile <= 1.0))
        throw Error("calibration: low_quantile must be in (0, 1], got " + std::to_string(options.low_quantile));
    if (!(options.floor_fraction > 0.0 && options.floor_fraction <= 1.0))
        throw Error("calibration: floor_fraction must be in (0, 1], got " + std::to_string(options.floor_fraction));
}

// --- profile reading ----------------------------------------------------------------------------

// A profile is flat; anything deeper than this is not one (the reading layer refuses it where the
// nesting goes too deep, without recursing).
constexpr std::size_t kMaxDepth = 4;

double read_number(const Json& doc, const std::string& key, const json::Context& ctx, double low, bool inclusive) {
    const auto it = doc.find(key);
    const std::string where = "member '" + key + "'";
    if (it == doc.end()) ctx.fail_at(doc, "", "missing member '" + key + "'");
    if (!it->is_number()) ctx.fail_at(*it, where, "expected a number, got " + std::string(it->type_name()));
    const double value = it->get<double>(); // finite: the reading layer refuses 1e999
    if (inclusive ? value < low : value <= low)
        ctx.fail_at(*it, where,
                    "expected a finite number " + std::string(inclusive ? ">= " : "> ") + std::to_string(low) +
                        ", got " + it->dump());
    return value;
}

} // namespace

Profile calibrate(const Track& translation_gesture, const Track& rotation_gesture, const Track& slow_gesture,
                  double rate_hz, const CalibrationOptions& options) {
    check_options(rate_hz, options);
    const Speeds translation = gesture_speeds("translation", translation_gesture, options);
    const Speeds rotation = gesture_speeds("rotation", rotation_gesture, options);
    const Speeds slow = gesture_speeds("minimal-speed", slow_gesture, options);

    Profile profile;
    profile.user = options.user;
    profile.rate_hz = rate_hz;
    const double min_v = robust_min_speed(translation.linear, "translation", translation_gesture, options);
    const double min_w = robust_min_speed(rotation.angular, "rotation", rotation_gesture, options);
    profile.rho = min_v / min_w;
    if (!(profile.rho > 0.0) || !std::isfinite(profile.rho))
        gesture_error("translation", translation_gesture, "the gesture does not move");

    std::vector<double> combined(slow.linear.size());
    for (std::size_t i = 0; i < combined.size(); ++i)
        combined[i] = std::max(slow.linear[i], profile.rho * slow.angular[i]);
    profile.still_floor_speed =
        options.floor_fraction * robust_min_speed(combined, "minimal-speed", slow_gesture, options);
    profile.still_floor_angular = profile.still_floor_speed / profile.rho;
    profile.still_relative = kDefaultStillRelative;
    return profile;
}

std::string format_profile(const Profile& profile) {
    Json doc;
    doc["format"] = kProfileFormat;
    doc["user"] = profile.user;
    doc["rate_hz"] = profile.rate_hz;
    doc["rho"] = profile.rho;
    doc["still_floor_speed"] = profile.still_floor_speed;
    doc["still_floor_angular"] = profile.still_floor_angular;
    doc["still_relative"] = profile.still_relative;
    return doc.dump(2) + "\n";
}

Profile parse_profile(std::string_view text, const std::string& source) {
    const json::Document parsed = json::parse_located(text, source, {}, json::Limits{kMaxDepth});
    const json::Context ctx(parsed);
    const Json& doc = parsed.root;
    if (!doc.is_object()) ctx.fail_at(doc, "", "expected a JSON object, got " + std::string(doc.type_name()));

    const auto format = doc.find("format");
    if (format == doc.end()) ctx.fail_at(doc, "", "missing member 'format' (expected \"smd-profile/1\")");
    if (!format->is_string()) ctx.fail_at(*format, "member 'format'", "expected a string");
    const auto& declared = format->get_ref<const std::string&>();
    if (declared != kProfileFormat) {
        if (declared.rfind("smd-profile/", 0) == 0)
            ctx.fail_at(*format, "member 'format'",
                        "unsupported version '" + declared + "' (this build reads " + std::string(kProfileFormat) + ")");
        ctx.fail_at(*format, "member 'format'", "not a profile: format '" + declared + "'");
    }
    for (const auto& item : doc.items()) {
        static constexpr std::array<std::string_view, 7> known = {
            "format", "user", "rate_hz", "rho", "still_floor_speed", "still_floor_angular", "still_relative"};
        if (std::find(known.begin(), known.end(), item.key()) == known.end())
            ctx.fail_at(item.value(), "member '" + item.key() + "'", "unknown member");
    }

    Profile profile;
    if (const auto user = doc.find("user"); user != doc.end()) {
        if (!user->is_string()) ctx.fail_at(*user, "member 'user'", "expected a string");
        profile.user = user->get<std::string>();
    }
    profile.rate_hz = read_number(doc, "rate_hz", ctx, 0.0, false);
    profile.rho = read_number(doc, "rho", ctx, 0.0, false);
    profile.still_floor_speed = read_number(doc, "still_floor_speed", ctx, 0.0, true);
    profile.still_floor_angular = read_number(doc, "still_floor_angular", ctx, 0.0, true);
    profile.still_relative = read_number(doc, "still_relative", ctx, 0.0, true);
    if (profile.still_relative >= 1.0)
        ctx.fail_at(doc["still_relative"], "member 'still_relative'",
                    "expected a fraction below 1, got " + doc["still_relative"].dump());
    return profile;
}

Profile read_profile(const std::string& path) {
    return parse_profile(read_text(path), path == "-" ? "<stdin>" : path);
}

void write_profile(const Profile& profile, const std::string& path) { write_text_atomic(path, format_profile(profile)); }

SegmenterParams params_from(const Profile& profile, SegmenterParams base) {
    base.rho = profile.rho;
    base.still_floor_speed = profile.still_floor_speed;
    base.still_floor_angular = profile.still_floor_angular;
    base.still_relative = profile.still_relative;
    return base;
}

} // namespace smd::recognition
