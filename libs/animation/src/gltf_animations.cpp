// gltf::read_animations (gltf_read.hpp): a loaded glTF document's animations (glTF 2.0 §3.11) as
// RawClips of the characters they move — joint translation, rotation and scale channels, and
// morph-target weights on the characters' mesh nodes — each sampler checked against its accessors.
#include "gltf_read.hpp"
#include "unique_name.hpp"

#include <map>
#include <set>
#include <utility>

namespace smd::animation::gltf {

namespace {

using Impl = GltfDocument::Impl;

Interpolation interpolation(const std::string& s, const std::string& file, const std::string& where) {
    if (s == "LINEAR" || s.empty()) return Interpolation::linear;
    if (s == "STEP") return Interpolation::step;
    if (s == "CUBICSPLINE") return Interpolation::cubic_spline;
    fail(file, where, "unknown interpolation " + in_quotes(s));
}

struct AnimationReader {
    const Impl& doc;
    const std::string& file;
    std::vector<GltfCharacter>& characters;
    std::vector<std::string>& warnings;
    std::map<int, AccessorData> cache; // a sampler's input is usually shared by many channels

    const AccessorData& accessor(int index, const std::string& what) {
        const auto it = cache.find(index);
        if (it != cache.end()) return it->second;
        return cache.emplace(index, read_accessor(doc.model, index, file, what)).first->second;
    }

    void read_all() {
        const tinygltf::Model& model = doc.model;
        const std::vector<int> carrier = carriers(doc);
        std::vector<std::map<int, std::size_t>> joint_of(doc.characters.size());
        for (std::size_t c = 0; c < doc.characters.size(); ++c)
            for (std::size_t k = 0; k < doc.characters[c].joints.size(); ++k)
                joint_of[c][doc.characters[c].joints[k]] = k;
        std::vector<std::set<std::string>> clip_names(doc.characters.size());

        for (std::size_t ai = 0; ai < model.animations.size(); ++ai) {
            const tinygltf::Animation& anim = model.animations[ai];
            const std::string name = anim.name.empty() ? "animation_" + std::to_string(ai) : anim.name;
            std::vector<RawClip> clips(doc.characters.size());
            std::vector<std::map<std::size_t, std::size_t>> track_of(doc.characters.size());
            std::set<std::pair<int, std::string>> seen;
            std::set<int> ignored_nodes;
            for (std::size_t ci = 0; ci < anim.channels.size(); ++ci) {
                const tinygltf::AnimationChannel& ch = anim.channels[ci];
                const std::string where = "animation " + in_quotes(name) + ", channel " + std::to_string(ci);
                if (ch.target_node < 0) {
                    warnings.push_back(file + ": " + where + ": no target node; ignored");
                    continue;
                }
                if (!valid_index(ch.target_node, model.nodes))
                    fail(file, where, "target node " + std::to_string(ch.target_node) + " does not exist");
                if (!valid_index(ch.sampler, anim.samplers))
                    fail(file, where, "sampler " + std::to_string(ch.sampler) + " does not exist");
                const std::string& path = ch.target_path;
                if (path != "translation" && path != "rotation" && path != "scale" && path != "weights") {
                    warnings.push_back(file + ": " + where + ": path " + in_quotes(path) + " not supported; ignored");
                    continue;
                }
                if (!seen.emplace(ch.target_node, path).second) {
                    warnings.push_back(file + ": " + where + ": a second channel for " +
                                       node_label(model, std::size_t(ch.target_node)) + " " + path + "; ignored");
                    continue;
                }
                std::vector<std::size_t> targets;
                if (path == "weights") {
                    if (carrier[std::size_t(ch.target_node)] >= 0)
                        targets.push_back(std::size_t(carrier[std::size_t(ch.target_node)]));
                } else {
                    for (std::size_t c = 0; c < doc.characters.size(); ++c)
                        if (joint_of[c].count(ch.target_node)) targets.push_back(c);
                }
                if (targets.empty()) {
                    if (ignored_nodes.insert(ch.target_node).second)
                        warnings.push_back(file + ": animation " + in_quotes(name) + ": " +
                                           node_label(model, std::size_t(ch.target_node)) +
                                           " belongs to no character; its channels are ignored");
                    continue;
                }
                read_channel(anim, ch, where, targets, joint_of, clips, track_of);
            }
            for (std::size_t c = 0; c < doc.characters.size(); ++c) {
                RawClip& clip = clips[c];
                if (clip.tracks.empty() && clip.weights.empty()) continue;
                clip.name = unique_name(name, clip_names[c]);
                try {
                    clip.validate(characters[c].skeleton);
                } catch (const Error& e) {
                    throw Error(Location{file, {}, {}, e.location().where}, e.message());
                }
                characters[c].clips.push_back(std::move(clip));
            }
        }
    }

    void read_channel(const tinygltf::Animation& anim, const tinygltf::AnimationChannel& ch, const std::string& where,
                      const std::vector<std::size_t>& targets, const std::vector<std::map<int, std::size_t>>& joint_of,
                      std::vector<RawClip>& clips, std::vector<std::map<std::size_t, std::size_t>>& track_of) {
        const tinygltf::Model& model = doc.model;
        const tinygltf::AnimationSampler& sampler = anim.samplers[std::size_t(ch.sampler)];
        const Interpolation interp = interpolation(sampler.interpolation, file, where);
        const std::size_t per_key = interp == Interpolation::cubic_spline ? 3 : 1;
        const AccessorData& input = accessor(sampler.input, where + ", sampler input");
        const tinygltf::Accessor& in_acc = model.accessors[std::size_t(sampler.input)];
        if (in_acc.type != TINYGLTF_TYPE_SCALAR || in_acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
            fail(file, where + ", sampler input", "must be a SCALAR FLOAT accessor");
        const AccessorData& output = accessor(sampler.output, where + ", sampler output");
        const tinygltf::Accessor& out_acc = model.accessors[std::size_t(sampler.output)];
        const int ct = out_acc.componentType;
        const bool is_float = ct == TINYGLTF_COMPONENT_TYPE_FLOAT;
        const bool is_normalized_int = out_acc.normalized && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT && !is_float;
        const std::string& path = ch.target_path;
        const std::string out_where = where + ", sampler output";
        if (path == "weights") {
            if (out_acc.type != TINYGLTF_TYPE_SCALAR || !(is_float || is_normalized_int))
                fail(file, out_where, "weights must be SCALAR FLOAT or normalized integers");
        } else if (path == "rotation") {
            if (out_acc.type != TINYGLTF_TYPE_VEC4 || !(is_float || is_normalized_int))
                fail(file, out_where, "rotations must be VEC4 FLOAT or normalized integers");
        } else if (out_acc.type != TINYGLTF_TYPE_VEC3 || !is_float) {
            fail(file, out_where, path + " must be a VEC3 FLOAT accessor");
        }
        std::vector<double> times(input.values.begin(), input.values.end());
        const std::size_t keys = times.size();
        std::size_t target_count = 1;
        if (path == "weights") {
            const tinygltf::Node& node = model.nodes[std::size_t(ch.target_node)];
            target_count = morph_targets(model, node);
            if (target_count == 0) {
                if (output.count % (keys * per_key) != 0)
                    fail(file, out_where,
                         std::to_string(output.count) + " weights do not divide into " + std::to_string(keys) +
                             " keys");
                target_count = output.count / (keys * per_key);
            }
        }
        const std::size_t expected = keys * per_key * (path == "weights" ? target_count : 1);
        if (output.count != expected)
            fail(file, out_where,
                 std::to_string(output.count) + " values for " + std::to_string(keys) + " keys (expected " +
                     std::to_string(expected) + ")");
        for (std::size_t c : targets) {
            RawClip& clip = clips[c];
            if (path == "weights") {
                RawWeightsTrack w;
                w.node = doc.node_names[std::size_t(ch.target_node)];
                w.target_count = target_count;
                w.interpolation = interp;
                w.times = times;
                w.values = output.values;
                clip.weights.push_back(std::move(w));
                continue;
            }
            const std::size_t joint = joint_of[c].at(ch.target_node);
            auto [it, fresh] = track_of[c].emplace(joint, clip.tracks.size());
            if (fresh) {
                clip.tracks.emplace_back();
                clip.tracks.back().joint = joint;
            }
            RawJointTrack& track = clip.tracks[it->second];
            const std::vector<double>& v = output.values;
            if (path == "rotation") {
                track.rotation.interpolation = interp;
                track.rotation.times = times;
                track.rotation.values.resize(output.count);
                for (std::size_t i = 0; i < output.count; ++i)
                    track.rotation.values[i] = glm::dquat(v[4 * i + 3], v[4 * i], v[4 * i + 1], v[4 * i + 2]);
            } else {
                KeyChannel<glm::dvec3>& channel = path == "translation" ? track.translation : track.scale;
                channel.interpolation = interp;
                channel.times = times;
                channel.values.resize(output.count);
                for (std::size_t i = 0; i < output.count; ++i)
                    channel.values[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
            }
        }
    }
};

} // namespace

void read_animations(const Impl& doc, std::vector<GltfCharacter>& characters, std::vector<std::string>& warnings) {
    AnimationReader{doc, doc.file, characters, warnings, {}}.read_all();
}

} // namespace smd::animation::gltf
