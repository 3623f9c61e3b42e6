// JSON form of trained HMM classifiers (hmm_classifier_json.hpp). Each HMM is an smd-hmm/1 object
// read and written by hmm_json.hpp, as in a model file of its own (hmm_io.cpp), so there is one
// per-model layout and one set of checks.

#include "hmm_classifier_json.hpp"

#include <smd/error.hpp>

#include "hmm_json.hpp"

#include "located_json.hpp"

#include <cstdint>

namespace smd::laban {

namespace {

const nlohmann::json& member(const nlohmann::json& j, const char* name, const detail::LocatedJson& ctx,
                             const std::string& prefix = "") {
    const nlohmann::json* value = detail::find(j, name);
    if (!value) ctx.fail_at(j, prefix + name, "missing member");
    return *value;
}

std::vector<double> numbers(const nlohmann::json& j, std::size_t count, const detail::LocatedJson& ctx,
                            const std::string& where) {
    if (!j.is_array() || j.size() != count)
        ctx.fail_at(j, where, "expected an array of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (std::size_t k = 0; k < count; ++k) {
        if (!j[k].is_number()) ctx.fail_at(j[k], where + "[" + std::to_string(k) + "]", "expected a number");
        out.push_back(j[k].get<double>());
    }
    return out;
}

} // namespace

nlohmann::json to_json(const HmmClassifier& c) {
    c.validate();
    nlohmann::json j;
    j["classifier"] = to_string(c.method);
    j["features"] = format_feature_sets(c.feature_sets);
    j["frames"] = c.frames;
    j["standardization"] = {
        {"names", signal_names(c.feature_sets)}, {"mean", c.feature_mean}, {"scale", c.feature_scale}};
    nlohmann::json models = nlohmann::json::array();
    for (std::size_t k = 0; k < c.models.size(); ++k) {
        nlohmann::json m = detail::hmm_to_json<nlohmann::json>(c.models[k]);
        m["class"] = c.class_names[k];
        models.push_back(std::move(m));
    }
    j["models"] = std::move(models);
    return j;
}

HmmClassifier hmm_classifier_from_json(const nlohmann::json& j, const detail::LocatedJson& ctx) {
    if (!j.is_object()) ctx.fail_at(j, "", "an HMM classifier is a JSON object");
    HmmClassifier c;
    const nlohmann::json& method = member(j, "classifier", ctx);
    if (!method.is_string()) ctx.fail_at(method, "classifier", "expected \"hmm-drive\" or \"hmm-element\"");
    try {
        c.method = parse_hmm_method(method.get<std::string>());
    } catch (const Error& e) {
        ctx.fail_at(method, "classifier", e.message());
    }
    const nlohmann::json& features = member(j, "features", ctx);
    if (!features.is_string()) ctx.fail_at(features, "features", "expected a feature-set name");
    try {
        c.feature_sets = parse_feature_sets(features.get<std::string>());
    } catch (const Error& e) {
        ctx.fail_at(features, "features", e.message());
    }
    const nlohmann::json& frames = member(j, "frames", ctx);
    // The reading layer stores every non-negative integer as unsigned.
    if (!frames.is_number_unsigned() || frames.get<std::uint64_t>() < 2)
        ctx.fail_at(frames, "frames", "expected a whole number of frames, at least 2");
    c.frames = static_cast<std::size_t>(frames.get<std::uint64_t>());
    const std::size_t d = signal_names(c.feature_sets).size();
    const nlohmann::json& st = member(j, "standardization", ctx);
    if (!st.is_object()) ctx.fail_at(st, "standardization", "expected an object with \"mean\" and \"scale\"");
    c.feature_mean = numbers(member(st, "mean", ctx, "standardization."), d, ctx, "standardization.mean");
    c.feature_scale = numbers(member(st, "scale", ctx, "standardization."), d, ctx, "standardization.scale");
    const nlohmann::json& models = member(j, "models", ctx);
    if (!models.is_array()) ctx.fail_at(models, "models", "expected an array of smd-hmm/1 models");
    for (std::size_t k = 0; k < models.size(); ++k) {
        const std::string where = "models[" + std::to_string(k) + "]";
        const nlohmann::json& m = models[k];
        if (!m.is_object()) ctx.fail_at(m, where, "expected an smd-hmm/1 model object");
        const nlohmann::json& name = member(m, "class", ctx, where + ".");
        if (!name.is_string()) ctx.fail_at(name, where + ".class", "expected a class name");
        c.class_names.push_back(name.get<std::string>());
        c.models.push_back(detail::hmm_from_json(m, ctx, where));
    }
    try {
        c.validate();
    } catch (const Error& e) {
        ctx.fail_at(detail::value_at(j, e.location().where), e.location().where, e.message());
    }
    return c;
}

} // namespace smd::laban
