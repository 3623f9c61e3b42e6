// gltf::parse_extras, gltf::emit_animations and gltf::emit_scene_animation (gltf_write.hpp): a
// character's clips as glTF animations — LINEAR samplers on one time accessor per (frame count,
// rate), channels only where a joint leaves its rest pose, rotations sign-continuous, morph weights
// resampled at the same times — and "scene", which plays every character's first one.
#include "gltf_write.hpp"

#include <smd/internal/json.hpp>

#include <algorithm>
#include <cmath>

namespace smd::animation::gltf {

namespace {

using tinygltf::Value;
using Impl = GltfDocument::Impl;

constexpr double change_tolerance = 1e-9;

Value to_value(const json::Json& j, int depth, const std::string& where) {
    if (depth > 64) fail({}, where, "extras nest deeper than 64 levels");
    switch (j.type()) {
    case json::Json::value_t::boolean: return Value(j.get<bool>());
    case json::Json::value_t::number_integer:
    case json::Json::value_t::number_unsigned: {
        const double d = j.get<double>();
        if (d >= double(std::numeric_limits<int>::min()) && d <= double(std::numeric_limits<int>::max()))
            return Value(j.get<int>());
        return Value(d);
    }
    case json::Json::value_t::number_float: return Value(j.get<double>());
    case json::Json::value_t::string: return Value(j.get<std::string>());
    case json::Json::value_t::array: {
        Value::Array a;
        for (const auto& e : j)
            a.push_back(to_value(e, depth + 1, where));
        return Value(std::move(a));
    }
    case json::Json::value_t::object: {
        Value::Object o;
        for (const auto& [k, v] : j.items())
            o.emplace(k, to_value(v, depth + 1, where));
        return Value(std::move(o));
    }
    default: return Value();
    }
}

// Value of a morph weights track at t (glTF interpolation), target_count values.
void evaluate_weights(const RawWeightsTrack& w, double t, std::vector<double>& out) {
    const std::size_t n = w.target_count;
    out.assign(n, 0.0);
    if (w.times.empty() || n == 0) return;
    const bool cubic = w.interpolation == Interpolation::cubic_spline;
    auto value = [&](std::size_t k, std::size_t i) {
        return cubic ? w.values[(3 * k + 1) * n + i] : w.values[k * n + i];
    };
    const std::size_t last = w.times.size() - 1;
    std::size_t k = 0;
    if (t <= w.times.front()) {
        k = 0;
    } else if (t >= w.times.back()) {
        k = last;
    } else {
        k = std::size_t(std::upper_bound(w.times.begin(), w.times.end(), t) - w.times.begin()) - 1;
        const double dt = w.times[k + 1] - w.times[k];
        const double u = dt > 0.0 ? (t - w.times[k]) / dt : 0.0;
        if (w.interpolation == Interpolation::step) {
            for (std::size_t i = 0; i < n; ++i)
                out[i] = value(k, i);
            return;
        }
        for (std::size_t i = 0; i < n; ++i) {
            if (!cubic) {
                out[i] = value(k, i) + (value(k + 1, i) - value(k, i)) * u;
                continue;
            }
            const double u2 = u * u, u3 = u2 * u;
            const double b = w.values[(3 * k + 2) * n + i], a = w.values[(3 * (k + 1)) * n + i];
            out[i] = value(k, i) * (2 * u3 - 3 * u2 + 1) + b * dt * (u3 - 2 * u2 + u) +
                     value(k + 1, i) * (-2 * u3 + 3 * u2) + a * dt * (u3 - u2);
        }
        return;
    }
    for (std::size_t i = 0; i < n; ++i)
        out[i] = value(k, i);
}

bool moved(const glm::dvec3& a, const glm::dvec3& b) {
    return std::abs(a.x - b.x) > change_tolerance || std::abs(a.y - b.y) > change_tolerance ||
           std::abs(a.z - b.z) > change_tolerance;
}

bool turned(const glm::dquat& a, const glm::dquat& b) {
    const glm::dquat d = glm::dot(a, b) < 0.0 ? -a - b : a - b;
    return std::abs(d.w) > change_tolerance || std::abs(d.x) > change_tolerance || std::abs(d.y) > change_tolerance ||
           std::abs(d.z) > change_tolerance;
}

int vec3_track(WriteState& glb, const Clip& clip, std::size_t j, bool scale) {
    std::vector<float> v;
    v.reserve(clip.frame_count() * 3);
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        const glm::dvec3& x = scale ? clip.at(f, j).scale : clip.at(f, j).translation;
        v.insert(v.end(), {float(x.x), float(x.y), float(x.z)});
    }
    return add_floats(glb.model, glb.bin, v, 3, TINYGLTF_TYPE_VEC3, 0);
}

int rotation_track(WriteState& glb, const Clip& clip, std::size_t j) {
    std::vector<float> v;
    v.reserve(clip.frame_count() * 4);
    glm::dquat previous(1, 0, 0, 0);
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        glm::dquat q = glm::normalize(clip.at(f, j).rotation);
        if (f > 0 && glm::dot(q, previous) < 0.0) q = -q;
        previous = q;
        v.insert(v.end(), {float(q.x), float(q.y), float(q.z), float(q.w)});
    }
    return add_floats(glb.model, glb.bin, v, 4, TINYGLTF_TYPE_VEC4, 0);
}

} // namespace

Value parse_extras(const std::string& text, const std::string& where) {
    if (text.empty()) return Value();
    // Through the reading layer: syntax errors, 1e999 and deep nesting come back with the line and
    // column inside the extras text.
    json::Json j;
    try {
        j = json::parse_document(text, {});
    } catch (const Error& e) {
        fail({}, where, "extras are not valid JSON: " + std::string(e.what()));
    }
    return to_value(j, 0, where);
}

void emit_animations(WriteState& glb, std::size_t c) {
    const GltfOutputCharacter& ch = glb.output.characters[c];
    const CharacterPlan& p = glb.plans[c];
    std::map<std::pair<std::size_t, double>, int> times;
    for (std::size_t a = 0; a < ch.animations.size(); ++a) {
        const GltfAnimation& ga = ch.animations[a];
        const Clip& clip = ga.clip;
        int& time = times[{clip.frame_count(), clip.rate_hz}];
        if (time == 0) {
            std::vector<float> t(clip.frame_count());
            for (std::size_t f = 0; f < clip.frame_count(); ++f)
                t[f] = float(double(f) / clip.rate_hz);
            time = add_floats(glb.model, glb.bin, t, 1, TINYGLTF_TYPE_SCALAR, 0) + 1; // +1: 0 means unset
        }
        const int input = time - 1;
        tinygltf::Animation anim;
        anim.name = p.animation_names[a];
        anim.extras = parse_extras(ga.extras_json, "animation " + in_quotes(anim.name));
        auto channel = [&](int node, const char* path, int output) {
            tinygltf::AnimationSampler s;
            s.input = input;
            s.output = output;
            s.interpolation = "LINEAR";
            anim.samplers.push_back(s);
            tinygltf::AnimationChannel chn;
            chn.sampler = int(anim.samplers.size()) - 1;
            chn.target_node = node;
            chn.target_path = path;
            anim.channels.push_back(chn);
        };
        for (std::size_t j = 0; j < clip.joint_count(); ++j) {
            const Transform& rest = ch.skeleton.joints[j].rest;
            bool t_moves = glb.options.all_channels, r_moves = glb.options.all_channels,
                 s_moves = glb.options.all_channels;
            for (std::size_t f = 0; f < clip.frame_count(); ++f) {
                const Transform& x = clip.at(f, j);
                t_moves = t_moves || moved(x.translation, rest.translation);
                r_moves = r_moves || turned(x.rotation, rest.rotation);
                s_moves = s_moves || moved(x.scale, rest.scale);
            }
            const int node = p.first_node + p.joint_nodes[j];
            if (t_moves) channel(node, "translation", vec3_track(glb, clip, j, false));
            if (r_moves) channel(node, "rotation", rotation_track(glb, clip, j));
            if (s_moves) channel(node, "scale", vec3_track(glb, clip, j, true));
        }
        if (anim.channels.empty()) channel(p.first_node + p.joint_nodes[0], "rotation", rotation_track(glb, clip, 0));
        for (const RawWeightsTrack& w : clip.weights) {
            const Impl& doc = ch.document->impl();
            const auto it = std::find(doc.node_names.begin(), doc.node_names.end(), w.node);
            const int source = int(it - doc.node_names.begin());
            const auto planned = p.planned_of_source.find(source);
            if (planned == p.planned_of_source.end()) {
                glb.report.warnings.push_back("animation " + in_quotes(anim.name) + ": node " + in_quotes(w.node) +
                                              " is not carried; its weights are dropped");
                continue;
            }
            std::vector<float> values;
            std::vector<double> frame;
            for (std::size_t f = 0; f < clip.frame_count(); ++f) {
                evaluate_weights(w, double(f) / clip.rate_hz, frame);
                for (double v : frame)
                    values.push_back(float(v));
            }
            channel(p.first_node + planned->second, "weights",
                    add_floats(glb.model, glb.bin, values, 1, TINYGLTF_TYPE_SCALAR, 0));
        }
        glb.report.channels += anim.channels.size();
        glb.model.animations.push_back(std::move(anim));
        if (a == 0) glb.first_animation.emplace_back(c, int(glb.model.animations.size()) - 1);
    }
}

void emit_scene_animation(WriteState& glb) {
    if ((glb.output.characters.size() < 2 && !glb.output.always_scene) || glb.first_animation.empty()) return;
    tinygltf::Animation scene;
    scene.name = "scene";
    scene.extras = parse_extras(glb.output.scene_extras_json, "animation 'scene'");
    for (const auto& [c, index] : glb.first_animation) {
        const tinygltf::Animation& a = glb.model.animations[std::size_t(index)];
        const int offset = int(scene.samplers.size());
        scene.samplers.insert(scene.samplers.end(), a.samplers.begin(), a.samplers.end());
        for (tinygltf::AnimationChannel chn : a.channels) {
            chn.sampler += offset;
            scene.channels.push_back(chn);
        }
    }
    glb.report.channels += scene.channels.size();
    glb.model.animations.push_back(std::move(scene));
}

} // namespace smd::animation::gltf
