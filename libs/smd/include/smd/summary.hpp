#pragma once
// Summaries of a take for people and scripts (smd-info).

#include <smd/action_list.hpp>
#include <smd/library.hpp>
#include <smd/take.hpp>

#include <glm/vec3.hpp>
#include <cstddef>
#include <string>
#include <vector>

namespace smd {

struct Statistics {
    double min = 0, max = 0, mean = 0, median = 0, p95 = 0;
};

struct TrackSummary {
    std::string id;
    std::string character;
    std::size_t samples = 0;
    double t_begin = 0, t_end = 0, duration = 0;
    double measured_rate_hz = 0;  // 1 / median sample interval (0 with fewer than 2 samples)
    glm::dvec3 bbox_min{0.0}, bbox_max{0.0};
    double path_length = 0;       // metres
    double rotation_length = 0;   // radians
    Statistics linear_speed;      // m/s
    Statistics angular_speed;     // rad/s
};

struct TakeSummary {
    double rate_hz = 0;
    std::string device;
    std::vector<TrackSummary> tracks;
};

TakeSummary summarize(const Take& take);
Statistics statistics(std::vector<double> values);  // empty → all zero

// Reports for people (aligned text) and scripts (a JSON document, "format": "smd-info/1").
std::string report_text(const TakeSummary& summary);
std::string report_json(const TakeSummary& summary);
std::string report_text(const Library& library);
std::string report_json(const Library& library);
std::string report_text(const ActionList& actions);
std::string report_json(const ActionList& actions);

} // namespace smd
