// The smd-stages/1 file (docs/formats.md#stages--smd-stages1-stagesjson): stage annotations of
// clips, read through the reading layer with every error located at its value, and written one clip
// a line.
#include <smd/animation/stages.hpp>

#include <smd/error.hpp>
#include <smd/io.hpp>

#include <smd/internal/json.hpp>

#include <algorithm>
#include <array>
#include <set>

namespace smd::animation {

const Stages* StageFile::find(std::string_view clip) const {
    for (const ClipStages& c : clips)
        if (c.clip == clip) return &c.stages;
    return nullptr;
}

namespace {

using json::Json;

constexpr std::array<const char*, action_stage_count> kStageNames{"preparation", "anticipation", "execution",
                                                                  "follow_through", "transition"};

std::string clip_where(const std::string& clip) { return "clip '" + clip + "'"; }

constexpr const char* kFormat = "smd-stages/1";

// Every error is located at the value it is about (line and column, through the reading layer).
void only_members(const Json& object, std::initializer_list<std::string_view> allowed, const json::Context& ctx,
                  const std::string& where) {
    for (const auto& item : object.items())
        if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
            ctx.fail_at(item.value(), where, "unknown member \"" + item.key() + "\"");
}

ClipStages parse_clip(const Json& value, std::size_t index, const json::Context& ctx) {
    std::string where = "clips[" + std::to_string(index) + "]";
    if (!value.is_object()) ctx.fail_at(value, where, "expected an object");
    const auto name = value.find("clip");
    if (name == value.end()) ctx.fail_at(value, where, "missing \"clip\"");
    if (!name->is_string() || name->get<std::string>().empty())
        ctx.fail_at(*name, where + ", \"clip\"", "expected a non-empty string");
    ClipStages out;
    out.clip = name->get<std::string>();
    where = clip_where(out.clip);
    only_members(value, {"clip", "preparation", "anticipation", "execution", "follow_through", "transition", "source"},
                 ctx, where);
    for (std::size_t k = 0; k < action_stage_count; ++k) {
        const std::string field = where + ", \"" + kStageNames[k] + "\"";
        const auto it = value.find(kStageNames[k]);
        if (it == value.end()) ctx.fail_at(value, where, std::string("missing \"") + kStageNames[k] + "\"");
        if (!it->is_number()) ctx.fail_at(*it, field, "expected a number (seconds)");
        out.stages.ends[k] = it->get<double>(); // finite: the reading layer refuses 1e999
    }
    out.stages.source = StageSource::manual;
    if (const auto it = value.find("source"); it != value.end()) {
        const std::string text = it->is_string() ? it->get<std::string>() : std::string();
        if (text == "computed")
            out.stages.source = StageSource::computed;
        else if (text != "manual")
            ctx.fail_at(*it, where + ", \"source\"", "expected \"manual\" or \"computed\"");
    }
    // Order and range of the times, located at the stage whose time is wrong.
    try {
        out.stages.validate(Location{ctx.source(), {}, {}, where});
    } catch (const Error& e) {
        const Json* at = &value;
        for (const char* stage : kStageNames)
            if (e.location().where.ends_with("\"" + std::string(stage) + "\"")) at = &value[stage];
        ctx.fail_at(*at, e.location().where, e.message());
    }
    return out;
}

} // namespace

StageFile parse_stages(std::string_view text, const std::string& source) {
    const json::Document parsed = json::parse_located(text, source);
    const json::Context ctx(parsed);
    const Json& document = parsed.root;
    if (!document.is_object()) ctx.fail_at(document, "document", "expected an object");
    only_members(document, {"format", "clips"}, ctx, "document");
    const auto format = document.find("format");
    if (format == document.end()) ctx.fail_at(document, "document", "missing \"format\" (expected \"smd-stages/1\")");
    if (!format->is_string() || format->get<std::string>() != kFormat)
        ctx.fail_at(*format, "\"format\"", "expected \"" + std::string(kFormat) + "\", found " + format->dump());
    const auto clips = document.find("clips");
    if (clips == document.end()) ctx.fail_at(document, "document", "missing \"clips\"");
    if (!clips->is_array()) ctx.fail_at(*clips, "\"clips\"", "expected an array");
    StageFile out;
    std::set<std::string, std::less<>> names;
    for (std::size_t i = 0; i < clips->size(); ++i) {
        ClipStages clip = parse_clip((*clips)[i], i, ctx);
        if (!names.insert(clip.clip).second)
            ctx.fail_at((*clips)[i], clip_where(clip.clip), "is listed twice (clips[" + std::to_string(i) + "])");
        out.clips.push_back(std::move(clip));
    }
    return out;
}

StageFile read_stages(const std::string& path) { return parse_stages(read_text(path), display_name(path)); }

std::string format_stages(const StageFile& file) {
    std::string out = "{\n  \"format\": \"" + std::string(kFormat) + "\",\n  \"clips\": [";
    for (std::size_t i = 0; i < file.clips.size(); ++i) {
        const ClipStages& clip = file.clips[i];
        clip.stages.validate(Location{{}, {}, {}, clip_where(clip.clip)});
        out += i == 0 ? "\n    {" : ",\n    {";
        out += "\"clip\": " + Json(clip.clip).dump(-1, ' ', false, Json::error_handler_t::replace);
        for (std::size_t k = 0; k < action_stage_count; ++k)
            out += ", \"" + std::string(kStageNames[k]) + "\": " + Json(clip.stages.ends[k]).dump();
        out += ", \"source\": \"" + std::string(to_string(clip.stages.source)) + "\"}";
    }
    out += file.clips.empty() ? "]\n}\n" : "\n  ]\n}\n";
    return out;
}

void write_stages(const StageFile& file, const std::string& path) { write_text_atomic(path, format_stages(file)); }

} // namespace smd::animation
