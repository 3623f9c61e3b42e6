// JSON form of the naive Bayes classifiers of thesis §4.4.1 (naive_bayes_json.hpp): the Gaussian
// model, one Effort axis (its kept features by name, their normalisation, the model and the
// selection's provenance) and the three axes of a Drive. Readers check every member, then the
// structure (validate()), and name the source and the member of any problem.

#include "naive_bayes_json.hpp"

#include <smd/error.hpp>

#include <cmath>
#include <limits>
#include <map>

namespace smd::laban {

namespace {

using nlohmann::json;

std::string join(const std::string& where, const std::string& name) {
    return where.empty() ? name : where + "." + name;
}

[[noreturn]] void fail(const std::string& source, const std::string& where, const std::string& message) {
    Location l;
    l.file = source;
    l.where = where;
    throw Error(l, message);
}

const json& member(const json& j, const std::string& name, const std::string& source, const std::string& where) {
    if (!j.is_object()) fail(source, where, "expected an object");
    const auto it = j.find(name);
    if (it == j.end()) fail(source, join(where, name), "missing member");
    return *it;
}

double number(const json& j, const std::string& source, const std::string& where) {
    if (!j.is_number()) fail(source, where, "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(source, where, "is not finite");
    return v;
}

const json& array(const json& j, std::size_t count, const std::string& source, const std::string& where) {
    if (!j.is_array()) fail(source, where, "expected an array");
    if (count != 0 && j.size() != count)
        fail(source, where, "has " + std::to_string(j.size()) + " entries, expected " + std::to_string(count));
    return j;
}

std::vector<double> row(const json& j, std::size_t count, const std::string& source, const std::string& where) {
    array(j, count, source, where);
    std::vector<double> out;
    for (std::size_t k = 0; k < j.size(); ++k)
        out.push_back(number(j[k], source, where + "[" + std::to_string(k) + "]"));
    return out;
}

// rows × cols numbers, row-major.
std::vector<double> matrix(const json& j, std::size_t rows, std::size_t cols, const std::string& source,
                           const std::string& where) {
    array(j, rows, source, where);
    std::vector<double> out;
    for (std::size_t r = 0; r < rows; ++r) {
        const std::vector<double> one = row(j[r], cols, source, where + "[" + std::to_string(r) + "]");
        out.insert(out.end(), one.begin(), one.end());
    }
    return out;
}

json rows_of(const std::vector<double>& values, std::size_t cols) {
    json out = json::array();
    for (std::size_t r = 0; cols > 0 && r < values.size() / cols; ++r)
        out.push_back(std::vector<double>(values.begin() + static_cast<std::ptrdiff_t>(r * cols),
                                          values.begin() + static_cast<std::ptrdiff_t>((r + 1) * cols)));
    return out;
}

// Runs a validate() and gives its error the source and the prefix.
template <class T>
void validated(const T& value, const std::string& source, const std::string& where) {
    try {
        value.validate();
    } catch (const Error& e) {
        fail(source, e.location().where.empty() ? where : join(where, e.location().where), e.message());
    }
}

} // namespace

json to_json(const GaussianNaiveBayes& model) {
    return json{{"classes", model.classes},
                {"prior", model.prior},
                {"means", rows_of(model.means, model.features)},
                {"vars", rows_of(model.vars, model.features)},
                {"epsilon", model.epsilon}};
}

json to_json(const AxisNaiveBayes& axis, const std::vector<std::string>& feature_names) {
    json relevance = json::array();
    for (const double r : axis.relevance)
        relevance.push_back(std::isinf(r) ? json("inf") : json(r));
    return json{{"features", kept_feature_names(axis, feature_names)},
                {"normalization", {{"min", axis.normalization.min}, {"range", axis.normalization.range}}},
                {"model", to_json(axis.model)},
                {"relevance", relevance},
                {"accuracy", axis.accuracy}};
}

json to_json(const DriveNaiveBayes& drive) {
    return json{{"classifier", "naive-bayes"},
                {"feature_names", drive.feature_names},
                {"space", to_json(drive.space, drive.feature_names)},
                {"time", to_json(drive.time, drive.feature_names)},
                {"weight", to_json(drive.weight, drive.feature_names)}};
}

GaussianNaiveBayes gaussian_nb_from_json(const json& j, const std::string& source, const std::string& where) {
    GaussianNaiveBayes m;
    const std::string w_classes = join(where, "classes");
    const json& classes = array(member(j, "classes", source, where), 0, source, w_classes);
    for (std::size_t k = 0; k < classes.size(); ++k) {
        if (!classes[k].is_number_integer())
            fail(source, w_classes + "[" + std::to_string(k) + "]", "expected an integer");
        m.classes.push_back(classes[k].get<int>());
    }
    const std::size_t nk = m.classes.size();
    m.prior = row(member(j, "prior", source, where), nk, source, join(where, "prior"));
    const json& means = array(member(j, "means", source, where), nk, source, join(where, "means"));
    m.features = nk > 0 && means[0].is_array() ? means[0].size() : 0;
    m.means = matrix(means, nk, m.features, source, join(where, "means"));
    m.vars = matrix(member(j, "vars", source, where), nk, m.features, source, join(where, "vars"));
    m.epsilon = number(member(j, "epsilon", source, where), source, join(where, "epsilon"));
    validated(m, source, where);
    return m;
}

AxisNaiveBayes axis_nb_from_json(const json& j, const std::vector<std::string>& feature_names,
                                 const std::string& source, const std::string& where) {
    std::map<std::string, std::size_t> index;
    for (std::size_t f = 0; f < feature_names.size(); ++f)
        index.emplace(feature_names[f], f);

    AxisNaiveBayes a;
    const std::string w_features = join(where, "features");
    const json& features = array(member(j, "features", source, where), 0, source, w_features);
    for (std::size_t k = 0; k < features.size(); ++k) {
        const std::string w = w_features + "[" + std::to_string(k) + "]";
        if (!features[k].is_string()) fail(source, w, "expected a feature name");
        const auto it = index.find(features[k].get<std::string>());
        if (it == index.end()) fail(source, w, "'" + features[k].get<std::string>() + "' is not a feature name");
        a.features.push_back(it->second);
    }
    const std::string w_norm = join(where, "normalization");
    const json& norm = member(j, "normalization", source, where);
    a.normalization.min = row(member(norm, "min", source, w_norm), a.features.size(), source, join(w_norm, "min"));
    a.normalization.range =
        row(member(norm, "range", source, w_norm), a.features.size(), source, join(w_norm, "range"));
    a.model = gaussian_nb_from_json(member(j, "model", source, where), source, join(where, "model"));

    const std::string w_rel = join(where, "relevance");
    const json& relevance = array(member(j, "relevance", source, where), 0, source, w_rel);
    for (std::size_t k = 0; k < relevance.size(); ++k) {
        const std::string w = w_rel + "[" + std::to_string(k) + "]";
        if (relevance[k].is_string() && relevance[k].get<std::string>() == "inf")
            a.relevance.push_back(std::numeric_limits<double>::infinity());
        else
            a.relevance.push_back(number(relevance[k], source, w));
    }
    a.accuracy = row(member(j, "accuracy", source, where), 0, source, join(where, "accuracy"));
    validated(a, source, where);
    return a;
}

DriveNaiveBayes drive_nb_from_json(const json& j, const std::string& source) {
    const json& classifier = member(j, "classifier", source, "");
    if (!classifier.is_string() || classifier.get<std::string>() != "naive-bayes")
        fail(source, "classifier", "expected \"naive-bayes\"");
    DriveNaiveBayes d;
    const json& names = array(member(j, "feature_names", source, ""), 0, source, "feature_names");
    for (std::size_t f = 0; f < names.size(); ++f) {
        if (!names[f].is_string()) fail(source, "feature_names[" + std::to_string(f) + "]", "expected a string");
        d.feature_names.push_back(names[f].get<std::string>());
    }
    d.space = axis_nb_from_json(member(j, "space", source, ""), d.feature_names, source, "space");
    d.time = axis_nb_from_json(member(j, "time", source, ""), d.feature_names, source, "time");
    d.weight = axis_nb_from_json(member(j, "weight", source, ""), d.feature_names, source, "weight");
    validated(d, source, "");
    return d;
}

} // namespace smd::laban
