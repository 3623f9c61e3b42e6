// JSON form of the naive Bayes classifiers of thesis §4.4.1 (naive_bayes_json.hpp): the Gaussian
// model, one Effort axis (its kept features by name, their normalisation, the model and the
// selection's provenance) and the three axes of a Drive. Readers check every member, then the
// structure (validate()), and locate any problem at its value in the file, naming the member.

#include "naive_bayes_json.hpp"

#include <smd/error.hpp>


#include "located_json.hpp"

#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>

namespace smd::laban {

namespace {

std::string join(const std::string& where, const std::string& name) {
    return where.empty() ? name : where + "." + name;
}

std::string index(const std::string& where, std::size_t k) { return where + "[" + std::to_string(k) + "]"; }

const nlohmann::json& member(const nlohmann::json& j, const std::string& name, const detail::LocatedJson& ctx,
                             const std::string& where) {
    if (!j.is_object()) ctx.fail_at(j, where, "expected an object");
    const nlohmann::json* value = detail::find(j, name);
    if (!value) ctx.fail_at(j, join(where, name), "missing member");
    return *value;
}

// The lexer refuses non-finite numbers, so a number of the document is finite.
double number(const nlohmann::json& j, const detail::LocatedJson& ctx, const std::string& where) {
    if (!j.is_number()) ctx.fail_at(j, where, "expected a number");
    return j.get<double>();
}

int integer(const nlohmann::json& j, const detail::LocatedJson& ctx, const std::string& where) {
    if (!j.is_number_integer()) ctx.fail_at(j, where, "expected an integer");
    const bool fits = j.is_number_unsigned() ? j.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT_MAX)
                                             : j.get<std::int64_t>() >= INT_MIN && j.get<std::int64_t>() <= INT_MAX;
    if (!fits) ctx.fail_at(j, where, "integer " + j.dump() + " is out of range");
    return j.is_number_unsigned() ? static_cast<int>(j.get<std::uint64_t>()) : static_cast<int>(j.get<std::int64_t>());
}

const nlohmann::json& array(const nlohmann::json& j, std::size_t count, const detail::LocatedJson& ctx,
                            const std::string& where) {
    if (!j.is_array()) ctx.fail_at(j, where, "expected an array");
    if (count != 0 && j.size() != count)
        ctx.fail_at(j, where, "has " + std::to_string(j.size()) + " entries, expected " + std::to_string(count));
    return j;
}

std::vector<double> row(const nlohmann::json& j, std::size_t count, const detail::LocatedJson& ctx,
                        const std::string& where) {
    array(j, count, ctx, where);
    std::vector<double> out;
    for (std::size_t k = 0; k < j.size(); ++k)
        out.push_back(number(j[k], ctx, index(where, k)));
    return out;
}

// rows × cols numbers, row-major.
std::vector<double> matrix(const nlohmann::json& j, std::size_t rows, std::size_t cols, const detail::LocatedJson& ctx,
                           const std::string& where) {
    array(j, rows, ctx, where);
    std::vector<double> out;
    for (std::size_t r = 0; r < rows; ++r) {
        const std::vector<double> one = row(j[r], cols, ctx, index(where, r));
        out.insert(out.end(), one.begin(), one.end());
    }
    return out;
}

nlohmann::json rows_of(const std::vector<double>& values, std::size_t cols) {
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t r = 0; cols > 0 && r < values.size() / cols; ++r)
        out.push_back(std::vector<double>(values.begin() + static_cast<std::ptrdiff_t>(r * cols),
                                          values.begin() + static_cast<std::ptrdiff_t>((r + 1) * cols)));
    return out;
}

// Runs a validate() and locates its error at the value it names below `j`, with the prefix.
template <class T>
void validated(const T& value, const nlohmann::json& j, const detail::LocatedJson& ctx, const std::string& where) {
    try {
        value.validate();
    } catch (const Error& e) {
        const std::string& named = e.location().where;
        ctx.fail_at(detail::value_at(j, named), named.empty() ? where : join(where, named), e.message());
    }
}

} // namespace

nlohmann::json to_json(const GaussianNaiveBayes& model) {
    return nlohmann::json{{"classes", model.classes},
                          {"prior", model.prior},
                          {"means", rows_of(model.means, model.features)},
                          {"vars", rows_of(model.vars, model.features)},
                          {"epsilon", model.epsilon}};
}

nlohmann::json to_json(const AxisNaiveBayes& axis, const std::vector<std::string>& feature_names) {
    nlohmann::json relevance = nlohmann::json::array();
    for (const double r : axis.relevance)
        relevance.push_back(std::isinf(r) ? nlohmann::json("inf") : nlohmann::json(r));
    return nlohmann::json{{"features", kept_feature_names(axis, feature_names)},
                          {"normalization", {{"min", axis.normalization.min}, {"range", axis.normalization.range}}},
                          {"model", to_json(axis.model)},
                          {"relevance", relevance},
                          {"accuracy", axis.accuracy}};
}

nlohmann::json to_json(const DriveNaiveBayes& drive) {
    return nlohmann::json{{"classifier", "naive-bayes"},
                          {"feature_names", drive.feature_names},
                          {"space", to_json(drive.space, drive.feature_names)},
                          {"time", to_json(drive.time, drive.feature_names)},
                          {"weight", to_json(drive.weight, drive.feature_names)}};
}

GaussianNaiveBayes gaussian_nb_from_json(const nlohmann::json& j, const detail::LocatedJson& ctx,
                                         const std::string& where) {
    GaussianNaiveBayes m;
    const std::string w_classes = join(where, "classes");
    const nlohmann::json& classes = array(member(j, "classes", ctx, where), 0, ctx, w_classes);
    for (std::size_t k = 0; k < classes.size(); ++k)
        m.classes.push_back(integer(classes[k], ctx, index(w_classes, k)));
    const std::size_t nk = m.classes.size();
    m.prior = row(member(j, "prior", ctx, where), nk, ctx, join(where, "prior"));
    const nlohmann::json& means = array(member(j, "means", ctx, where), nk, ctx, join(where, "means"));
    m.features = nk > 0 && means[0].is_array() ? means[0].size() : 0;
    m.means = matrix(means, nk, m.features, ctx, join(where, "means"));
    m.vars = matrix(member(j, "vars", ctx, where), nk, m.features, ctx, join(where, "vars"));
    m.epsilon = number(member(j, "epsilon", ctx, where), ctx, join(where, "epsilon"));
    validated(m, j, ctx, where);
    return m;
}

AxisNaiveBayes axis_nb_from_json(const nlohmann::json& j, const std::vector<std::string>& feature_names,
                                 const detail::LocatedJson& ctx, const std::string& where) {
    std::map<std::string, std::size_t> by_name;
    for (std::size_t f = 0; f < feature_names.size(); ++f)
        by_name.emplace(feature_names[f], f);

    AxisNaiveBayes a;
    const std::string w_features = join(where, "features");
    const nlohmann::json& features = array(member(j, "features", ctx, where), 0, ctx, w_features);
    for (std::size_t k = 0; k < features.size(); ++k) {
        const std::string w = index(w_features, k);
        if (!features[k].is_string()) ctx.fail_at(features[k], w, "expected a feature name");
        const std::string& name = features[k].get_ref<const std::string&>();
        const auto it = by_name.find(name);
        if (it == by_name.end()) ctx.fail_at(features[k], w, "'" + name + "' is not a feature name");
        a.features.push_back(it->second);
    }
    const std::string w_norm = join(where, "normalization");
    const nlohmann::json& norm = member(j, "normalization", ctx, where);
    a.normalization.min = row(member(norm, "min", ctx, w_norm), a.features.size(), ctx, join(w_norm, "min"));
    a.normalization.range = row(member(norm, "range", ctx, w_norm), a.features.size(), ctx, join(w_norm, "range"));
    a.model = gaussian_nb_from_json(member(j, "model", ctx, where), ctx, join(where, "model"));

    const std::string w_rel = join(where, "relevance");
    const nlohmann::json& relevance = array(member(j, "relevance", ctx, where), 0, ctx, w_rel);
    for (std::size_t k = 0; k < relevance.size(); ++k) {
        if (relevance[k].is_string() && relevance[k].get_ref<const std::string&>() == "inf")
            a.relevance.push_back(std::numeric_limits<double>::infinity());
        else
            a.relevance.push_back(number(relevance[k], ctx, index(w_rel, k)));
    }
    a.accuracy = row(member(j, "accuracy", ctx, where), 0, ctx, join(where, "accuracy"));
    validated(a, j, ctx, where);
    return a;
}

DriveNaiveBayes drive_nb_from_json(const nlohmann::json& j, const detail::LocatedJson& ctx) {
    const nlohmann::json& classifier = member(j, "classifier", ctx, "");
    if (!classifier.is_string() || classifier.get_ref<const std::string&>() != "naive-bayes")
        ctx.fail_at(classifier, "classifier", "expected \"naive-bayes\"");
    DriveNaiveBayes d;
    const nlohmann::json& names = array(member(j, "feature_names", ctx, ""), 0, ctx, "feature_names");
    for (std::size_t f = 0; f < names.size(); ++f) {
        if (!names[f].is_string()) ctx.fail_at(names[f], index("feature_names", f), "expected a string");
        d.feature_names.push_back(names[f].get<std::string>());
    }
    d.space = axis_nb_from_json(member(j, "space", ctx, ""), d.feature_names, ctx, "space");
    d.time = axis_nb_from_json(member(j, "time", ctx, ""), d.feature_names, ctx, "time");
    d.weight = axis_nb_from_json(member(j, "weight", ctx, ""), d.feature_names, ctx, "weight");
    validated(d, j, ctx, "");
    return d;
}

nlohmann::json to_json(const AxisLogistic& a) {
    return nlohmann::json{{"mean", a.mean}, {"scale", a.scale}, {"weights", a.weights},
                          {"bias", a.bias}, {"c", a.c},         {"rows", a.rows}};
}

AxisLogistic axis_logistic_from_json(const nlohmann::json& j, std::size_t features, const detail::LocatedJson& ctx,
                                     const std::string& where) {
    AxisLogistic a;
    a.mean = row(member(j, "mean", ctx, where), features, ctx, join(where, "mean"));
    a.scale = row(member(j, "scale", ctx, where), features, ctx, join(where, "scale"));
    a.weights = row(member(j, "weights", ctx, where), features, ctx, join(where, "weights"));
    a.bias = number(member(j, "bias", ctx, where), ctx, join(where, "bias"));
    a.c = number(member(j, "c", ctx, where), ctx, join(where, "c"));
    const int rows = integer(member(j, "rows", ctx, where), ctx, join(where, "rows"));
    if (rows < 0) ctx.fail_at(member(j, "rows", ctx, where), join(where, "rows"), "must not be negative");
    a.rows = static_cast<std::size_t>(rows);
    try {
        a.validate(features);
    } catch (const Error& e) {
        const std::string& named = e.location().where;
        ctx.fail_at(detail::value_at(j, named), join(where, named), e.message());
    }
    return a;
}

nlohmann::json to_json(const DriveLogistic& drive) {
    return nlohmann::json{{"classifier", "logistic"},
                          {"feature_names", drive.feature_names},
                          {"space", to_json(drive.space)},
                          {"time", to_json(drive.time)},
                          {"weight", to_json(drive.weight)}};
}

DriveLogistic drive_logistic_from_json(const nlohmann::json& j, const detail::LocatedJson& ctx) {
    const nlohmann::json& classifier = member(j, "classifier", ctx, "");
    if (!classifier.is_string() || classifier.get_ref<const std::string&>() != "logistic")
        ctx.fail_at(classifier, "classifier", "expected \"logistic\"");
    DriveLogistic d;
    const nlohmann::json& names = array(member(j, "feature_names", ctx, ""), 0, ctx, "feature_names");
    for (std::size_t f = 0; f < names.size(); ++f) {
        if (!names[f].is_string()) ctx.fail_at(names[f], index("feature_names", f), "expected a string");
        d.feature_names.push_back(names[f].get<std::string>());
    }
    if (d.feature_names.empty()) ctx.fail_at(names, "feature_names", "is empty");
    d.space = axis_logistic_from_json(member(j, "space", ctx, ""), d.feature_names.size(), ctx, "space");
    d.time = axis_logistic_from_json(member(j, "time", ctx, ""), d.feature_names.size(), ctx, "time");
    d.weight = axis_logistic_from_json(member(j, "weight", ctx, ""), d.feature_names.size(), ctx, "weight");
    return d;
}

} // namespace smd::laban
