// Reading and writing smd-hmm/1 models and {"sequences": ...} data for the Gaussian HMM
// (hmm_io.hpp). nlohmann_json writes the shortest decimal that reads back to the same double, so a
// model survives a round trip bit for bit.

#include <smd/laban/hmm_io.hpp>

#include <smd/error.hpp>
#include <smd/io.hpp>

#include "json_support.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace smd::laban {

namespace {

using nlohmann::json;

using detail::at;
using detail::parse_json;

const json& member(const json& j, const char* name, const std::string& source) {
    const auto it = j.find(name);
    if (it == j.end()) throw Error(at(source, name), "missing member");
    return *it;
}

double number(const json& j, const std::string& source, const std::string& where) {
    if (!j.is_number()) throw Error(at(source, where), "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) throw Error(at(source, where), "is not finite");
    return v;
}

// A row of `count` numbers (count 0: any length, returned).
std::vector<double> row(const json& j, std::size_t count, const std::string& source, const std::string& where) {
    if (!j.is_array()) throw Error(at(source, where), "expected an array of numbers");
    if (count != 0 && j.size() != count)
        throw Error(at(source, where),
                    "has " + std::to_string(j.size()) + " entries, expected " + std::to_string(count));
    std::vector<double> out;
    out.reserve(j.size());
    for (std::size_t k = 0; k < j.size(); ++k)
        out.push_back(number(j[k], source, where + "[" + std::to_string(k) + "]"));
    return out;
}

// An array of `rows` rows of `cols` numbers, appended to out.
void matrix(const json& j, std::size_t rows, std::size_t cols, const std::string& source, const std::string& where,
            std::vector<double>& out) {
    if (!j.is_array()) throw Error(at(source, where), "expected an array of arrays");
    if (j.size() != rows)
        throw Error(at(source, where), "has " + std::to_string(j.size()) + " rows, expected " + std::to_string(rows));
    for (std::size_t r = 0; r < rows; ++r) {
        const std::vector<double> v = row(j[r], cols, source, where + "[" + std::to_string(r) + "]");
        out.insert(out.end(), v.begin(), v.end());
    }
}

json rows_of(const std::vector<double>& v, std::size_t rows, std::size_t cols, std::size_t offset = 0) {
    json out = json::array();
    for (std::size_t r = 0; r < rows; ++r) {
        json line = json::array();
        for (std::size_t c = 0; c < cols; ++c)
            line.push_back(v[offset + r * cols + c]);
        out.push_back(std::move(line));
    }
    return out;
}

} // namespace

GaussianHmm parse_hmm(std::string_view text, const std::string& source) {
    const json j = parse_json(text, source);
    if (!j.is_object()) throw Error(at(source, ""), "an smd-hmm/1 model is a JSON object");
    const json& format = member(j, "format", source);
    if (!format.is_string() || format.get<std::string>() != "smd-hmm/1")
        throw Error(at(source, "format"), "expected \"smd-hmm/1\", found " + format.dump());
    GaussianHmm m;
    const json& cov = member(j, "covariance", source);
    const std::string kind = cov.is_string() ? cov.get<std::string>() : std::string();
    if (kind == "diag")
        m.covariance = Covariance::diag;
    else if (kind == "full")
        m.covariance = Covariance::full;
    else
        throw Error(at(source, "covariance"), "expected \"diag\" or \"full\", found " + cov.dump());
    m.start = row(member(j, "start", source), 0, source, "start");
    m.states = m.start.size();
    if (m.states == 0) throw Error(at(source, "start"), "an HMM needs at least one state");
    matrix(member(j, "trans", source), m.states, m.states, source, "trans", m.trans);
    const json& means = member(j, "means", source);
    if (!means.is_array() || means.empty() || !means[0].is_array() || means[0].empty())
        throw Error(at(source, "means"), "expected one non-empty row of means per state");
    m.dimension = means[0].size();
    matrix(means, m.states, m.dimension, source, "means", m.means);
    if (m.covariance == Covariance::diag) {
        matrix(member(j, "vars", source), m.states, m.dimension, source, "vars", m.vars);
    } else {
        const json& c = member(j, "covariances", source);
        if (!c.is_array() || c.size() != m.states)
            throw Error(at(source, "covariances"), "expected one D × D matrix per state");
        for (std::size_t i = 0; i < m.states; ++i)
            matrix(c[i], m.dimension, m.dimension, source, "covariances[" + std::to_string(i) + "]", m.vars);
    }
    try {
        m.validate();
    } catch (const Error& e) {
        throw Error(at(source, e.location().where), e.message());
    }
    return m;
}

GaussianHmm read_hmm(const std::string& path) { return parse_hmm(read_text(path), display_name(path)); }

std::string format_hmm(const GaussianHmm& m, const std::vector<double>& history) {
    m.validate();
    nlohmann::ordered_json j;
    j["format"] = "smd-hmm/1";
    j["covariance"] = m.covariance == Covariance::diag ? "diag" : "full";
    j["start"] = m.start;
    j["trans"] = rows_of(m.trans, m.states, m.states);
    j["means"] = rows_of(m.means, m.states, m.dimension);
    if (m.covariance == Covariance::diag) {
        j["vars"] = rows_of(m.vars, m.states, m.dimension);
    } else {
        json c = json::array();
        for (std::size_t i = 0; i < m.states; ++i)
            c.push_back(rows_of(m.vars, m.dimension, m.dimension, i * m.dimension * m.dimension));
        j["covariances"] = c;
    }
    if (!history.empty()) {
        json h = json::array();
        for (double v : history)
            if (std::isfinite(v))
                h.push_back(v);
            else
                h.push_back(nullptr); // −inf: a sequence impossible under the model
        j["log_likelihood_history"] = h;
    }
    return j.dump(2) + "\n";
}

void write_hmm(const GaussianHmm& model, const std::string& path, const std::vector<double>& history) {
    write_text_atomic(path, format_hmm(model, history));
}

std::vector<Sequence> parse_sequences(std::string_view text, const std::string& source) {
    const json j = parse_json(text, source);
    if (!j.is_object()) throw Error(at(source, ""), "HMM data is a JSON object with a \"sequences\" member");
    const json& seqs = member(j, "sequences", source);
    if (!seqs.is_array() || seqs.empty())
        throw Error(at(source, "sequences"), "expected a non-empty array of sequences");
    std::vector<Sequence> out;
    out.reserve(seqs.size());
    for (std::size_t s = 0; s < seqs.size(); ++s) {
        const std::string where = "sequences[" + std::to_string(s) + "]";
        const json& q = seqs[s];
        if (!q.is_array() || q.empty()) throw Error(at(source, where), "expected a non-empty array of frames");
        if (!q[0].is_array() || q[0].empty()) throw Error(at(source, where + "[0]"), "expected an array of features");
        Sequence seq;
        seq.frames = q.size();
        seq.dimension = s == 0 ? q[0].size() : out[0].dimension;
        seq.values.reserve(seq.frames * seq.dimension);
        for (std::size_t t = 0; t < q.size(); ++t) {
            const std::vector<double> f = row(q[t], seq.dimension, source, where + "[" + std::to_string(t) + "]");
            seq.values.insert(seq.values.end(), f.begin(), f.end());
        }
        out.push_back(std::move(seq));
    }
    return out;
}

std::vector<Sequence> read_sequences(const std::string& path) {
    return parse_sequences(read_text(path), display_name(path));
}

std::string format_sequences(const std::vector<Sequence>& data) {
    json seqs = json::array();
    for (const Sequence& s : data)
        seqs.push_back(rows_of(s.values, s.frames, s.dimension));
    json j;
    j["sequences"] = std::move(seqs);
    return j.dump() + "\n";
}

void write_sequences(const std::vector<Sequence>& data, const std::string& path) {
    write_text_atomic(path, format_sequences(data));
}

} // namespace smd::laban
