// Reading and writing smd-hmm/1 models and {"sequences": ...} data for the Gaussian HMM
// (hmm_io.hpp). Models are small and read as located documents (json.hpp); sequence data is bulk
// (hundreds of sequences of hundreds of frames) and is pulled by the lexer (json_reader.hpp) straight
// into each Sequence's values, a frame row at a time, with no document tree. The writers give the
// shortest decimal that reads back to the same double, so a model survives a round trip bit for bit.

#include <smd/laban/hmm_io.hpp>

#include <smd/error.hpp>
#include <smd/io.hpp>

#include "hmm_json.hpp"

#include <smd/internal/json.hpp>

#include <nlohmann/json.hpp>

namespace smd::laban {

namespace {

std::string join(const std::string& where, const std::string& name) {
    return where.empty() ? name : where + "." + name;
}

std::string index(const std::string& where, std::size_t k) { return where + "[" + std::to_string(k) + "]"; }

const nlohmann::json& member(const nlohmann::json& object, const char* name, const detail::LocatedJson& ctx,
                             const std::string& where) {
    const nlohmann::json* value = detail::find(object, name);
    if (!value) ctx.fail_at(object, join(where, name), "missing member");
    return *value;
}

// A row of `count` numbers (count 0: any length).
std::vector<double> row(const nlohmann::json& j, std::size_t count, const detail::LocatedJson& ctx,
                        const std::string& where) {
    if (!j.is_array()) ctx.fail_at(j, where, "expected an array of numbers");
    if (count != 0 && j.size() != count)
        ctx.fail_at(j, where, "has " + std::to_string(j.size()) + " entries, expected " + std::to_string(count));
    std::vector<double> out;
    out.reserve(j.size());
    for (std::size_t k = 0; k < j.size(); ++k) {
        // The lexer refuses non-finite numbers, so a number of the document is finite.
        if (!j[k].is_number()) ctx.fail_at(j[k], index(where, k), "expected a number");
        out.push_back(j[k].get<double>());
    }
    return out;
}

// An array of `rows` rows of `cols` numbers, appended to out.
void matrix(const nlohmann::json& j, std::size_t rows, std::size_t cols, const detail::LocatedJson& ctx,
            const std::string& where, std::vector<double>& out) {
    if (!j.is_array()) ctx.fail_at(j, where, "expected an array of arrays");
    if (j.size() != rows)
        ctx.fail_at(j, where, "has " + std::to_string(j.size()) + " rows, expected " + std::to_string(rows));
    for (std::size_t r = 0; r < rows; ++r) {
        const std::vector<double> v = row(j[r], cols, ctx, index(where, r));
        out.insert(out.end(), v.begin(), v.end());
    }
}

// --- sequence data, streamed -----------------------------------------------------------------

// The first frame of the data, which fixes the dimension: read entry by entry, since its length is
// not known yet.
void first_frame(json::Reader& reader, const std::string& where, std::vector<double>& values) {
    if (reader.peek() != json::Kind::array)
        reader.fail(std::string("expected an array of features, got ") + json::kind_name(reader.peek()), where);
    const std::size_t at = reader.offset();
    reader.begin_array();
    for (std::size_t k = 0; reader.next_element(); ++k) {
        reader.expect(json::Kind::number, index(where, k));
        values.push_back(reader.number());
    }
    if (values.empty()) reader.fail_at(at, "expected an array of features", where);
}

// One sequence: frames of `dimension` features (0: not known yet, set by the first frame) read into
// seq.values.
void read_sequence(json::Reader& reader, std::size_t s, std::size_t& dimension, Sequence& seq) {
    auto where = [s] { return "sequences[" + std::to_string(s) + "]"; };
    if (reader.peek() != json::Kind::array)
        reader.fail(std::string("expected a non-empty array of frames, got ") + json::kind_name(reader.peek()),
                    where());
    const std::size_t at = reader.offset();
    reader.begin_array();
    std::size_t t = 0;
    for (; reader.next_element(); ++t) {
        if (dimension == 0) {
            first_frame(reader, index(where(), 0), seq.values);
            dimension = seq.values.size();
            continue;
        }
        if (reader.peek() != json::Kind::array)
            reader.fail(std::string("expected an array of features, got ") + json::kind_name(reader.peek()),
                        index(where(), t));
        const std::size_t row_at = reader.offset();
        const std::size_t filled = seq.values.size();
        seq.values.resize(filled + dimension);
        const json::Reader::RowResult read = reader.number_row(seq.values.data() + filled, dimension);
        if (read.bad_entry)
            reader.fail_at(read.bad_offset, std::string("expected a number, got ") + json::kind_name(reader.peek()),
                           index(index(where(), t), *read.bad_entry));
        if (read.count != dimension)
            reader.fail_at(row_at,
                           "has " + std::to_string(read.count) + " entries, expected " + std::to_string(dimension),
                           index(where(), t));
    }
    if (t == 0) reader.fail_at(at, "expected a non-empty array of frames", where());
    seq.frames = t;
    seq.dimension = dimension;
}

void read_sequence_list(json::Reader& reader, std::vector<Sequence>& out) {
    if (reader.peek() != json::Kind::array)
        reader.fail(std::string("expected a non-empty array of sequences, got ") + json::kind_name(reader.peek()),
                    "sequences");
    const std::size_t at = reader.offset();
    reader.begin_array();
    out.clear();
    std::size_t dimension = 0;
    for (std::size_t s = 0; reader.next_element(); ++s) {
        Sequence& seq = out.emplace_back();
        // Sequences are mostly of one length: one allocation each.
        if (s > 0) seq.values.reserve(out[s - 1].values.size());
        read_sequence(reader, s, dimension, seq);
    }
    if (out.empty()) reader.fail_at(at, "expected a non-empty array of sequences", "sequences");
}

} // namespace

namespace detail {

GaussianHmm hmm_from_json(const nlohmann::json& j, const LocatedJson& ctx, const std::string& where) {
    if (!j.is_object()) ctx.fail_at(j, where, "an smd-hmm/1 model is a JSON object");
    const nlohmann::json& format = member(j, "format", ctx, where);
    if (!format.is_string() || format.get_ref<const std::string&>() != "smd-hmm/1")
        ctx.fail_at(format, join(where, "format"), "expected \"smd-hmm/1\", found " + format.dump());
    GaussianHmm m;
    const nlohmann::json& cov = member(j, "covariance", ctx, where);
    const std::string kind = cov.is_string() ? cov.get<std::string>() : std::string();
    if (kind == "diag")
        m.covariance = Covariance::diag;
    else if (kind == "full")
        m.covariance = Covariance::full;
    else
        ctx.fail_at(cov, join(where, "covariance"), "expected \"diag\" or \"full\", found " + cov.dump());
    const std::string at_start = join(where, "start");
    const nlohmann::json& start = member(j, "start", ctx, where);
    m.start = row(start, 0, ctx, at_start);
    m.states = m.start.size();
    if (m.states == 0) ctx.fail_at(start, at_start, "an HMM needs at least one state");
    matrix(member(j, "trans", ctx, where), m.states, m.states, ctx, join(where, "trans"), m.trans);
    const std::string at_means = join(where, "means");
    const nlohmann::json& means = member(j, "means", ctx, where);
    if (!means.is_array() || means.empty() || !means[0].is_array() || means[0].empty())
        ctx.fail_at(means, at_means, "expected one non-empty row of means per state");
    m.dimension = means[0].size();
    matrix(means, m.states, m.dimension, ctx, at_means, m.means);
    if (m.covariance == Covariance::diag) {
        matrix(member(j, "vars", ctx, where), m.states, m.dimension, ctx, join(where, "vars"), m.vars);
    } else {
        const std::string at_cov = join(where, "covariances");
        const nlohmann::json& c = member(j, "covariances", ctx, where);
        if (!c.is_array() || c.size() != m.states) ctx.fail_at(c, at_cov, "expected one D × D matrix per state");
        for (std::size_t i = 0; i < m.states; ++i)
            matrix(c[i], m.dimension, m.dimension, ctx, index(at_cov, i), m.vars);
    }
    try {
        m.validate();
    } catch (const Error& e) {
        const std::string& named = e.location().where;
        ctx.fail_at(value_at(j, named), named.empty() ? where : join(where, named), e.message());
    }
    return m;
}

} // namespace detail

GaussianHmm parse_hmm(std::string_view text, const std::string& source) {
    const detail::LocatedJson document(text, source);
    return detail::hmm_from_json(document.root(), document, "");
}

GaussianHmm read_hmm(const std::string& path) { return parse_hmm(read_text(path), display_name(path)); }

std::string format_hmm(const GaussianHmm& m, const std::vector<double>& history) {
    m.validate();
    return detail::hmm_to_json<nlohmann::ordered_json>(m, history).dump(2) + "\n";
}

void write_hmm(const GaussianHmm& model, const std::string& path, const std::vector<double>& history) {
    write_text_atomic(path, format_hmm(model, history));
}

std::vector<Sequence> parse_sequences(std::string_view text, const std::string& source) {
    json::Reader reader(text, source, {}, json::Limits{json::kMaxDepth});
    if (reader.peek() != json::Kind::object)
        reader.fail(std::string("HMM data is a JSON object with a \"sequences\" member, got ") +
                        json::kind_name(reader.peek()),
                    "");
    const std::size_t at = reader.offset();
    reader.begin_object();
    std::vector<Sequence> out;
    bool found = false;
    std::string_view key;
    while (reader.next_member(key)) {
        if (key == "sequences") {
            read_sequence_list(reader, out); // a repeated member: the last one counts, as in a document
            found = true;
        } else {
            reader.skip(); // e.g. what `smd-laban features` writes around its sequences
        }
    }
    reader.finish();
    if (!found) reader.fail_at(at, "missing member", "sequences");
    return out;
}

std::vector<Sequence> read_sequences(const std::string& path) {
    return parse_sequences(read_text(path), display_name(path));
}

std::string format_sequences(const std::vector<Sequence>& data) {
    nlohmann::json seqs = nlohmann::json::array();
    for (const Sequence& s : data) {
        nlohmann::json frames = nlohmann::json::array();
        for (std::size_t t = 0; t < s.frames; ++t)
            frames.push_back(std::vector<double>(s.frame(t), s.frame(t) + s.dimension));
        seqs.push_back(std::move(frames));
    }
    nlohmann::json j;
    j["sequences"] = std::move(seqs);
    return j.dump() + "\n";
}

void write_sequences(const std::vector<Sequence>& data, const std::string& path) {
    write_text_atomic(path, format_sequences(data));
}

} // namespace smd::laban
