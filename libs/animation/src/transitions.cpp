#include <smd/animation/transitions.hpp>

#include <smd/animation/stages.hpp>
#include <smd/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace smd::animation {

FrameFeatures frame_features(const Clip& clip, const Skeleton& skeleton, std::size_t motion_root,
                             const FeatureWeights& weights) {
    if (motion_root >= skeleton.size())
        throw Error("clip '" + clip.name + "': motion root " + std::to_string(motion_root) + " is not a joint");
    std::vector<glm::dvec3> p = world_joint_positions(clip, skeleton);
    const std::size_t n = clip.frame_count(), joints = skeleton.size();
    for (std::size_t f = 0; f < n; ++f) {
        const glm::dvec3 root = p[f * joints + motion_root];
        for (std::size_t j = 0; j < joints; ++j) {
            p[f * joints + j].x -= root.x;
            p[f * joints + j].z -= root.z;
        }
    }
    // Derivatives: central differences inside, one-sided at the ends (a single frame has none).
    auto derivative = [&](const std::vector<glm::dvec3>& x) {
        std::vector<glm::dvec3> d(x.size(), glm::dvec3(0.0));
        if (n < 2) return d;
        const double rate = clip.rate_hz;
        for (std::size_t f = 0; f < n; ++f) {
            const std::size_t a = f == 0 ? 0 : f - 1, b = f + 1 == n ? f : f + 1;
            const double span = double(b - a) / rate;
            for (std::size_t j = 0; j < joints; ++j)
                d[f * joints + j] = (x[b * joints + j] - x[a * joints + j]) / span;
        }
        return d;
    };
    const std::vector<glm::dvec3> v = derivative(p);
    const std::vector<glm::dvec3> a = derivative(v);
    const std::vector<glm::dvec3> jerk = derivative(a);

    // The body is compared: the motion root and what hangs from it. Joints above it and helpers
    // beside it (root-level IK targets, attachments.hpp) add zeros: they repeat the body or carry
    // the clip's travel.
    const std::vector<bool> body = subtree_of(skeleton, motion_root);
    FrameFeatures features;
    features.frame_count = n;
    features.dimension = 12 * joints;
    features.values.assign(n * features.dimension, 0.0);
    const std::vector<glm::dvec3>* parts[4] = {&p, &v, &a, &jerk};
    for (std::size_t f = 0; f < n; ++f) {
        double* out = features.values.data() + f * features.dimension;
        for (std::size_t j = 0; j < joints; ++j)
            for (std::size_t k = 0; k < 4; ++k) {
                const glm::dvec3& x = (*parts[k])[f * joints + j];
                for (int c = 0; c < 3; ++c)
                    *out++ = body[j] ? weights[k] * x[c] : 0.0;
            }
    }
    return features;
}

DistanceMap distance_map(const FrameFeatures& source, const FrameFeatures& target) {
    if (source.dimension != target.dimension)
        throw Error("distance map: feature dimensions differ (" + std::to_string(source.dimension) + " and " +
                    std::to_string(target.dimension) + ")");
    DistanceMap map;
    map.rows = source.frame_count;
    map.cols = target.frame_count;
    map.values.resize(map.rows * map.cols);
    for (std::size_t i = 0; i < map.rows; ++i) {
        const double* s = source.frame(i);
        for (std::size_t j = 0; j < map.cols; ++j) {
            const double* t = target.frame(j);
            double sum = 0.0;
            for (std::size_t k = 0; k < source.dimension; ++k) {
                const double d = s[k] - t[k];
                sum += d * d;
            }
            map.values[i * map.cols + j] = std::sqrt(sum);
        }
    }
    return map;
}

std::vector<std::pair<std::size_t, std::size_t>> local_minima(const DistanceMap& map, std::size_t row0, std::size_t row1,
                                                              std::size_t col0, std::size_t col1) {
    std::vector<std::pair<std::size_t, std::size_t>> minima;
    if (map.rows == 0 || map.cols == 0) return minima;
    row1 = std::min(row1, map.rows - 1);
    col1 = std::min(col1, map.cols - 1);
    for (std::size_t i = row0; i <= row1; ++i)
        for (std::size_t j = col0; j <= col1; ++j) {
            const double d = map.at(i, j);
            bool lowest = true, below_one = false;
            for (int di = -1; di <= 1 && lowest; ++di)
                for (int dj = -1; dj <= 1; ++dj) {
                    if (di == 0 && dj == 0) continue;
                    const auto ni = static_cast<std::ptrdiff_t>(i) + di, nj = static_cast<std::ptrdiff_t>(j) + dj;
                    if (ni < 0 || nj < 0 || ni >= static_cast<std::ptrdiff_t>(map.rows) ||
                        nj >= static_cast<std::ptrdiff_t>(map.cols))
                        continue;
                    const double e = map.at(static_cast<std::size_t>(ni), static_cast<std::size_t>(nj));
                    if (e < d) {
                        lowest = false;
                        break;
                    }
                    if (d < e) below_one = true;
                }
            if (lowest && below_one) minima.emplace_back(i, j);
        }
    return minima;
}

TransitionTimes transition_policy(const Stages& source, const Stages& target) {
    TransitionTimes times;
    if (!target.empty(ActionStage::preparation))
        times.target = target.end(ActionStage::preparation) / 2.0;
    else if (!target.empty(ActionStage::anticipation))
        times.target = target.end(ActionStage::anticipation) / 2.0;
    else
        times.target = 0.0;
    if (!source.empty(ActionStage::transition))
        times.source = (source.end(ActionStage::transition) + source.end(ActionStage::follow_through)) / 2.0;
    else if (!source.empty(ActionStage::follow_through))
        times.source = source.end(ActionStage::follow_through);
    else
        times.source = source.end(ActionStage::transition);
    return times;
}

Transition find_transition(const Clip& source, const Stages& source_stages, const Clip& target,
                           const Stages& target_stages, const Skeleton& skeleton, std::size_t motion_root,
                           const TransitionParams& params) {
    if (source.frame_count() == 0 || target.frame_count() == 0)
        throw Error("transition '" + source.name + "' → '" + target.name + "': a clip has no frames");
    return find_transition(source, source_stages, frame_features(source, skeleton, motion_root, params.weights),
                           target, target_stages, frame_features(target, skeleton, motion_root, params.weights));
}

Transition find_transition(const Clip& source, const Stages& source_stages, const FrameFeatures& fs,
                           const Clip& target, const Stages& target_stages, const FrameFeatures& ft) {
    if (source.frame_count() == 0 || target.frame_count() == 0)
        throw Error("transition '" + source.name + "' → '" + target.name + "': a clip has no frames");
    if (fs.frame_count != source.frame_count() || ft.frame_count != target.frame_count())
        throw Error("transition '" + source.name + "' → '" + target.name + "': features of other clips");
    auto frame_of = [](double t, const Clip& clip) {
        const double f = std::round(t * clip.rate_hz);
        return static_cast<std::size_t>(std::clamp(f, 0.0, double(clip.frame_count() - 1)));
    };
    Transition result;
    result.policy = transition_policy(source_stages, target_stages);
    // The window that cuts no execution: source frames from its execution's end, target frames up to
    // its execution's start.
    const std::size_t row0 = frame_of(source_stages.end(ActionStage::execution), source);
    const std::size_t col1 = frame_of(target_stages.start(ActionStage::execution), target);

    // Only the window and a ring of neighbours around it are computed: the rest of the map cannot
    // be chosen (a long sequence joins hundreds of clips, and the whole map is most of its cost).
    const std::size_t r0 = row0 > 0 ? row0 - 1 : 0;
    const std::size_t c1 = std::min(col1 + 1, target.frame_count() - 1);
    auto slice = [](const FrameFeatures& f, std::size_t first, std::size_t last) {
        FrameFeatures out;
        out.frame_count = last - first + 1;
        out.dimension = f.dimension;
        out.values.assign(f.values.begin() + static_cast<std::ptrdiff_t>(first * f.dimension),
                          f.values.begin() + static_cast<std::ptrdiff_t>((last + 1) * f.dimension));
        return out;
    };
    const DistanceMap window = distance_map(slice(fs, r0, source.frame_count() - 1), slice(ft, 0, c1));
    auto distance_at = [&](std::size_t i, std::size_t j) { return window.at(i - r0, j); };
    auto minima = local_minima(window, row0 - r0, window.rows - 1, 0, col1);
    for (auto& [i, j] : minima)
        i += r0;
    if (minima.empty()) {
        result.source_frame = std::max(row0, frame_of(result.policy.source, source));
        result.target_frame = std::min(col1, frame_of(result.policy.target, target));
        result.distance = distance_at(result.source_frame, result.target_frame);
        result.local_minimum = false;
        return result;
    }
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [i, j] : minima) {
        const double di = double(i) / source.rate_hz - result.policy.source,
                     dj = double(j) / target.rate_hz - result.policy.target;
        const double d = di * di + dj * dj;
        if (d < best) {
            best = d;
            result.source_frame = i;
            result.target_frame = j;
        }
    }
    result.distance = distance_at(result.source_frame, result.target_frame);
    return result;
}

} // namespace smd::animation
