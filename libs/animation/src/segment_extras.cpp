// The `extras.segments` contract of a transferred scene: its one encoder and one decoder.
#include <smd/animation/segment_extras.hpp>

#include <smd/internal/json.hpp>

#include <cmath>
#include <tuple>
#include <utility>

namespace smd::animation {

using smd::json::Json;

namespace {

// A record's "t0" and "t1": finite, t0 <= t1.
std::pair<double, double> read_times(const Json& record, const json::Context& ctx, const std::string& at) {
    for (const char* key : {"t0", "t1"}) {
        const Json* t = json::find(record, key);
        if (!t || !t->is_number() || !std::isfinite(t->get<double>()))
            ctx.fail(at, std::string("needs a finite number '") + key + "'");
    }
    const double t0 = json::find(record, "t0")->get<double>(), t1 = json::find(record, "t1")->get<double>();
    if (t1 < t0) ctx.fail(at, "ends (t1) before it starts (t0)");
    return {t0, t1};
}

} // namespace

std::string segments_extras_json(std::span<const SegmentRecord> segments, const std::string& take,
                                 std::span<const InteractionRecord> interactions) {
    Json out = Json::object();
    if (!take.empty()) out["take"] = take;
    Json list = Json::array();
    for (const SegmentRecord& s : segments) {
        Json e = Json::object();
        e["action"] = s.action;
        if (!s.clip.empty()) e["clip"] = s.clip;
        e["t0"] = s.t0;
        e["t1"] = s.t1;
        if (s.effort && !s.effort->neutral()) e["effort"] = json::effort_json(*s.effort);
        if (s.cycles != 1) e["cycles"] = s.cycles;
        if (s.last_cycle_fraction < 1.0) e["last_cycle_fraction"] = s.last_cycle_fraction;
        if (!s.character.empty()) e["character"] = s.character;
        list.push_back(std::move(e));
    }
    out["segments"] = std::move(list);
    if (!interactions.empty()) {
        Json played = Json::array();
        for (const InteractionRecord& i : interactions) {
            Json contacts = Json::array();
            for (const ContactRecord& c : i.contacts)
                contacts.push_back(Json{{"t", c.t}, {"a", Json{{"node", c.a}}}, {"b", Json{{"node", c.b}}}});
            played.push_back(Json{{"interaction", i.interaction},
                                  {"tracks", i.characters},
                                  {"t0", i.t0},
                                  {"t1", i.t1},
                                  {"method", i.method},
                                  {"contacts", std::move(contacts)}});
        }
        out["interactions"] = std::move(played);
    }
    return out.dump();
}

std::vector<InteractionRecord> read_interaction_extras(const std::string& extras_json, const std::string& file,
                                                       const std::string& where) {
    std::vector<InteractionRecord> out;
    if (extras_json.empty()) return out;
    const json::Context ctx(file);
    const Json extras = json::parse_document(extras_json, file);
    if (!extras.is_object()) return out;
    const Json* list = json::find(extras, "interactions");
    if (!list) return out;
    if (!list->is_array()) ctx.fail(where + ", extras.interactions", "is not an array");
    for (std::size_t k = 0; k < list->size(); ++k) {
        const Json& x = (*list)[k];
        const std::string at = where + ", extras.interactions[" + std::to_string(k) + "]";
        if (!x.is_object()) ctx.fail(at, "is not an object");
        InteractionRecord r;
        const Json* name = json::find(x, "interaction");
        if (!name || !name->is_string()) ctx.fail(at, "needs an 'interaction' name");
        r.interaction = name->get<std::string>();
        const Json* tracks = json::find(x, "tracks");
        if (!tracks || !tracks->is_array() || tracks->empty()) ctx.fail(at, "needs 'tracks', the characters in role order");
        for (const Json& t : *tracks) {
            if (!t.is_string()) ctx.fail(at, "'tracks' holds a non-string");
            r.characters.push_back(t.get<std::string>());
        }
        std::tie(r.t0, r.t1) = read_times(x, ctx, at);
        r.method = json::optional_string(x, "method", ctx, at);
        if (const Json* contacts = json::find(x, "contacts")) {
            if (!contacts->is_array()) ctx.fail(at + ", contacts", "is not an array");
            for (std::size_t c = 0; c < contacts->size(); ++c) {
                const Json& y = (*contacts)[c];
                const std::string cat = at + ", contacts[" + std::to_string(c) + "]";
                if (!y.is_object()) ctx.fail(cat, "is not an object");
                ContactRecord record;
                const Json* t = json::find(y, "t");
                if (!t || !t->is_number() || !std::isfinite(t->get<double>())) ctx.fail(cat, "needs a finite 't'");
                record.t = t->get<double>();
                auto node = [&](const char* end) {
                    const Json* e = json::find(y, end);
                    const Json* n = e && e->is_object() ? json::find(*e, "node") : nullptr;
                    if (!n || !n->is_string() || n->get<std::string>().empty())
                        ctx.fail(cat, std::string("needs '") + end + "': {\"node\": NAME}");
                    return n->get<std::string>();
                };
                record.a = node("a");
                record.b = node("b");
                r.contacts.push_back(std::move(record));
            }
        }
        out.push_back(std::move(r));
    }
    return out;
}

std::vector<SegmentRecord> read_segments_extras(const std::string& extras_json, const std::string& file,
                                                const std::string& where) {
    std::vector<SegmentRecord> out;
    if (extras_json.empty()) return out;
    const json::Context ctx(file);
    const Json extras = json::parse_document(extras_json, file);
    if (!extras.is_object()) return out;
    const Json* segments = json::find(extras, "segments");
    if (!segments) return out;
    if (!segments->is_array()) ctx.fail(where + ", extras.segments", "is not an array");
    for (std::size_t k = 0; k < segments->size(); ++k) {
        const Json& s = (*segments)[k];
        const std::string at = where + ", extras.segments[" + std::to_string(k) + "]";
        SegmentRecord record;
        const Json* action = s.is_object() ? json::find(s, "action") : nullptr;
        if (!action || !action->is_string()) ctx.fail(at, "needs an 'action' name");
        record.action = action->get<std::string>();
        std::tie(record.t0, record.t1) = read_times(s, ctx, at);
        record.clip = json::optional_string(s, "clip", ctx, at);
        record.character = json::optional_string(s, "character", ctx, at);
        if (const Json* effort = json::find(s, "effort"))
            record.effort = json::read_effort(*effort, ctx, json::member_where(at, "effort"));
        if (const Json* cycles = json::find(s, "cycles"))
            record.cycles = json::get_index(*cycles, ctx, at + ", cycles");
        if (const Json* fraction = json::find(s, "last_cycle_fraction"))
            record.last_cycle_fraction = json::get_finite(*fraction, ctx, at + ", last_cycle_fraction");
        out.push_back(std::move(record));
    }
    return out;
}

} // namespace smd::animation
