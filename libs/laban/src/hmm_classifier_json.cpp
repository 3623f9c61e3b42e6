// JSON form of trained HMM classifiers (hmm_classifier_json.hpp). Each HMM goes through the
// smd-hmm/1 writer and reader (hmm_io.cpp), so there is one per-model layout and one set of checks.

#include "hmm_classifier_json.hpp"

#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/laban/hmm_io.hpp>

#include <cmath>

namespace smd::laban {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& where, const std::string& message) {
    Location l;
    l.file = source;
    l.where = where;
    throw Error(l, message);
}

const json& member(const json& j, const char* name, const std::string& source, const std::string& prefix = "") {
    const auto it = j.find(name);
    if (it == j.end()) fail(source, prefix + name, "missing member");
    return *it;
}

std::vector<double> numbers(const json& j, std::size_t count, const std::string& source, const std::string& where) {
    if (!j.is_array() || j.size() != count)
        fail(source, where, "expected an array of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (std::size_t k = 0; k < count; ++k) {
        if (!j[k].is_number()) fail(source, where + "[" + std::to_string(k) + "]", "expected a number");
        out.push_back(j[k].get<double>());
    }
    return out;
}

} // namespace

json to_json(const HmmClassifier& c) {
    c.validate();
    json j;
    j["classifier"] = to_string(c.method);
    j["features"] = format_feature_sets(c.feature_sets);
    j["frames"] = c.frames;
    j["standardization"] = {
        {"names", signal_names(c.feature_sets)}, {"mean", c.feature_mean}, {"scale", c.feature_scale}};
    json models = json::array();
    for (std::size_t k = 0; k < c.models.size(); ++k) {
        json m = json::parse(format_hmm(c.models[k]));
        m["class"] = c.class_names[k];
        models.push_back(std::move(m));
    }
    j["models"] = std::move(models);
    return j;
}

HmmClassifier hmm_classifier_from_json(const json& j, const std::string& source) {
    if (!j.is_object()) fail(source, "", "an HMM classifier is a JSON object");
    HmmClassifier c;
    const json& method = member(j, "classifier", source);
    if (!method.is_string()) fail(source, "classifier", "expected \"hmm-drive\" or \"hmm-element\"");
    try {
        c.method = parse_hmm_method(method.get<std::string>());
    } catch (const Error& e) {
        fail(source, "classifier", e.message());
    }
    const json& features = member(j, "features", source);
    if (!features.is_string()) fail(source, "features", "expected a feature-set name");
    try {
        c.feature_sets = parse_feature_sets(features.get<std::string>());
    } catch (const Error& e) {
        fail(source, "features", e.message());
    }
    const json& frames = member(j, "frames", source);
    if (!frames.is_number_unsigned() || frames.get<std::size_t>() < 2)
        fail(source, "frames", "expected a whole number of frames, at least 2");
    c.frames = frames.get<std::size_t>();
    const std::size_t d = signal_names(c.feature_sets).size();
    const json& st = member(j, "standardization", source);
    if (!st.is_object()) fail(source, "standardization", "expected an object with \"mean\" and \"scale\"");
    c.feature_mean = numbers(member(st, "mean", source, "standardization."), d, source, "standardization.mean");
    c.feature_scale = numbers(member(st, "scale", source, "standardization."), d, source, "standardization.scale");
    const json& models = member(j, "models", source);
    if (!models.is_array()) fail(source, "models", "expected an array of smd-hmm/1 models");
    for (std::size_t k = 0; k < models.size(); ++k) {
        const std::string where = "models[" + std::to_string(k) + "]";
        const json& m = models[k];
        if (!m.is_object()) fail(source, where, "expected an smd-hmm/1 model object");
        const json& name = member(m, "class", source, where + ".");
        if (!name.is_string()) fail(source, where + ".class", "expected a class name");
        c.class_names.push_back(name.get<std::string>());
        json model = m;
        model.erase("class");
        try {
            c.models.push_back(parse_hmm(model.dump(), source));
        } catch (const Error& e) {
            fail(source, where + (e.location().where.empty() ? "" : "." + e.location().where), e.message());
        }
    }
    try {
        c.validate();
    } catch (const Error& e) {
        fail(source, e.location().where, e.message());
    }
    return c;
}

} // namespace smd::laban
