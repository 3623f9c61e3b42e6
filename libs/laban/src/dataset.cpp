// The smd-laban-dataset/1 manifest (dataset.hpp): Effort-labelled examples for the classifiers of
// thesis §4.4 — reading with validation of labels and ranges, path resolution against the
// manifest's folder, deterministic writing, and loading of each example's track.
#include <smd/laban/dataset.hpp>

#include <smd/error.hpp>
#include <smd/io.hpp>


#include "located_json.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>

namespace smd::laban {

namespace {

constexpr const char* kFormat = "smd-laban-dataset/1";

std::string entry(std::size_t index, const std::string& take) {
    std::string where = "example " + std::to_string(index + 1);
    if (!take.empty()) where += " ('" + take + "')";
    return where;
}

int read_label(const nlohmann::json& object, const char* key, const detail::LocatedJson& ctx,
               const std::string& where) {
    const nlohmann::json* value = detail::find(object, key);
    if (!value || value->is_null()) return 0;
    if (!value->is_number_integer())
        ctx.fail_at(*value, where, std::string("'") + key + "' must be -1, 0 or 1 (got " + value->dump() + ")");
    // An unsigned beyond int64 must not wrap into range.
    if (value->is_number_unsigned() ? value->get<std::uint64_t>() > 1
                                    : value->get<std::int64_t>() < -1 || value->get<std::int64_t>() > 1)
        ctx.fail_at(*value, where, std::string("'") + key + "' must be -1, 0 or 1 (got " + value->dump() + ")");
    return static_cast<int>(value->get<std::int64_t>());
}

std::optional<std::size_t> read_index(const nlohmann::json& object, const char* key, const detail::LocatedJson& ctx,
                                      const std::string& where) {
    const nlohmann::json* value = detail::find(object, key);
    if (!value) return std::nullopt;
    // Every non-negative integer is stored unsigned by the reading layer.
    if (!value->is_number_unsigned())
        ctx.fail_at(*value, where,
                    std::string("'") + key + "' must be a non-negative integer (got " + value->dump() + ")");
    return static_cast<std::size_t>(value->get<std::uint64_t>());
}

std::string read_string(const nlohmann::json& object, const char* key, const detail::LocatedJson& ctx,
                        const std::string& where) {
    const nlohmann::json* value = detail::find(object, key);
    if (!value) return {};
    if (!value->is_string()) ctx.fail_at(*value, where, std::string("'") + key + "' must be a string");
    return value->get<std::string>();
}

} // namespace

Effort LabelledExample::effort() const {
    Effort e;
    if (space != 0) e.space = static_cast<double>(space);
    if (time != 0) e.time = static_cast<double>(time);
    if (weight != 0) e.weight = static_cast<double>(weight);
    if (flow != 0) e.flow = static_cast<double>(flow);
    return e;
}

LabanDataset parse_laban_dataset(std::string_view text, const std::string& source, const std::string& base_dir) {
    const detail::LocatedJson ctx(text, source);
    const nlohmann::json& doc = ctx.root();
    if (!doc.is_object()) ctx.fail_at(doc, "", "a dataset manifest must be a JSON object");
    const nlohmann::json* format = detail::find(doc, "format");
    if (!format || !format->is_string() || format->get_ref<const std::string&>() != kFormat)
        ctx.fail_at(format ? *format : doc, "",
                    std::string("format must be \"") + kFormat + "\"" +
                        (format ? " (got " + format->dump() + ")" : ""));
    const nlohmann::json* examples = detail::find(doc, "examples");
    if (!examples || !examples->is_array()) ctx.fail_at(examples ? *examples : doc, "", "'examples' must be an array");
    LabanDataset dataset;
    dataset.examples.reserve(examples->size());
    for (std::size_t i = 0; i < examples->size(); ++i) {
        const nlohmann::json& je = (*examples)[i];
        std::string at = entry(i, {});
        if (!je.is_object()) ctx.fail_at(je, at, "an example must be an object");
        LabelledExample ex;
        const nlohmann::json* take = detail::find(je, "take");
        if (!take || !take->is_string() || take->get_ref<const std::string&>().empty())
            ctx.fail_at(take ? *take : je, at, "'take' must be a non-empty string (the take's path)");
        ex.take = take->get<std::string>();
        at = entry(i, ex.take);
        const std::filesystem::path p(ex.take);
        ex.path = p.is_absolute() || base_dir.empty() ? ex.take : (std::filesystem::path(base_dir) / p).string();
        ex.track = read_string(je, "track", ctx, at);
        ex.first = read_index(je, "first", ctx, at);
        ex.last = read_index(je, "last", ctx, at);
        if (ex.first.has_value() != ex.last.has_value())
            ctx.fail_at(je, at, "give both 'first' and 'last', or neither");
        if (ex.first && *ex.first > *ex.last)
            ctx.fail_at(*detail::find(je, "first"), at,
                        "'first' (" + std::to_string(*ex.first) + ") is after 'last' (" + std::to_string(*ex.last) +
                            ")");
        ex.space = read_label(je, "space", ctx, at);
        ex.time = read_label(je, "time", ctx, at);
        ex.weight = read_label(je, "weight", ctx, at);
        ex.flow = read_label(je, "flow", ctx, at);
        ex.performer = read_string(je, "performer", ctx, at);
        ex.shape = read_string(je, "shape", ctx, at);
        dataset.examples.push_back(std::move(ex));
    }
    return dataset;
}

LabanDataset read_laban_dataset(const std::string& path) {
    const std::string base = path == "-" ? std::string{} : std::filesystem::path(path).parent_path().string();
    return parse_laban_dataset(read_text(path), display_name(path), base);
}

std::string format_laban_dataset(const LabanDataset& dataset) {
    nlohmann::ordered_json examples = nlohmann::ordered_json::array();
    for (const LabelledExample& ex : dataset.examples) {
        nlohmann::ordered_json je;
        je["take"] = ex.take;
        if (!ex.track.empty()) je["track"] = ex.track;
        if (ex.first && ex.last) {
            je["first"] = *ex.first;
            je["last"] = *ex.last;
        }
        je["space"] = ex.space;
        je["time"] = ex.time;
        je["weight"] = ex.weight;
        je["flow"] = ex.flow;
        if (!ex.performer.empty()) je["performer"] = ex.performer;
        if (!ex.shape.empty()) je["shape"] = ex.shape;
        examples.push_back(std::move(je));
    }
    // One example a line: readable, and diffs stay small.
    std::string out = "{\"format\": \"" + std::string(kFormat) + "\",\n \"examples\": [";
    const nlohmann::ordered_json& list = examples;
    for (std::size_t i = 0; i < list.size(); ++i)
        out += (i == 0 ? "\n  " : ",\n  ") + list[i].dump();
    out += list.empty() ? "]}\n" : "\n ]}\n";
    return out;
}

void write_laban_dataset(const LabanDataset& dataset, const std::string& path) {
    write_text_atomic(path, format_laban_dataset(dataset));
}

ExampleTrack load_example(const LabanDataset& dataset, std::size_t index, const std::string& source) {
    if (index >= dataset.examples.size())
        throw Error(Location{source, {}, {}, {}}, "no example " + std::to_string(index + 1) + " (the manifest has " +
                                                      std::to_string(dataset.examples.size()) + ")");
    const LabelledExample& ex = dataset.examples[index];
    const Location at{source, {}, {}, entry(index, ex.take)};
    const std::string path = ex.path.empty() ? ex.take : ex.path;
    ExampleTrack out;
    try {
        const Take take = read_any_take(path);
        out.track = select_track(take, ex.track, display_name(path));
    } catch (const Error& e) {
        throw Error(at, e.what());
    }
    if (out.track.samples.empty()) throw Error(at, "track '" + out.track.id + "' has no samples");
    out.first = ex.first.value_or(0);
    out.last = ex.last.value_or(out.track.samples.size() - 1);
    if (out.last >= out.track.samples.size())
        throw Error(at, "range [" + std::to_string(out.first) + ", " + std::to_string(out.last) +
                            "] is out of bounds: track '" + out.track.id + "' has " +
                            std::to_string(out.track.samples.size()) + " samples");
    return out;
}

std::vector<ExampleTrack> load_examples(const LabanDataset& dataset, const std::string& source) {
    std::vector<ExampleTrack> out;
    out.reserve(dataset.examples.size());
    for (std::size_t i = 0; i < dataset.examples.size(); ++i)
        out.push_back(load_example(dataset, i, source));
    return out;
}

} // namespace smd::laban
