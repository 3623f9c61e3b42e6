// Reader and writer of action libraries, format smd-library/1
// (docs/formats.md#action-library--smd-library1-libraryjson): the actions that can be recognized
// (thesis §4.1.2: cyclic, in place, jumping; §4.5 loop), their clips, the state they require and set
// (§6.3.3), and the interactions between characters with their constraints (§6.2, §6.3: proxemic
// distance, view, mutual view, state). Pattern syntax is checked by libs/recognition.
#include <smd/error.hpp>
#include <smd/file_kind.hpp>
#include <smd/io.hpp>

#include <smd/internal/file_text.hpp>
#include <smd/internal/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace smd {

namespace {

using json::Json;

constexpr std::string_view kLibraryFormat = "smd-library/1";


std::map<std::string, bool> read_state(const Json& object, std::string_view key, const json::Context& ctx,
                                       const std::string& where) {
    std::map<std::string, bool> state;
    const Json* value = json::find(object, key);
    if (!value) return state;
    const std::string at = json::member_where(where, key);
    json::expect_object(*value, ctx, at);
    for (const auto& [name, flag] : value->items()) {
        if (name.empty()) ctx.fail(at, "empty state variable name");
        state[name] = json::get_bool(flag, ctx, json::member_where(at, name));
    }
    return state;
}

// "templates": [[[x, y, z, rx, ry, rz], ...], ...]: at most kMaxTemplates of 2 to kMaxTemplatePoints
// finite points.
std::vector<std::vector<std::array<double, 6>>> read_templates(const Json& object, const json::Context& ctx,
                                                               const std::string& where) {
    std::vector<std::vector<std::array<double, 6>>> out;
    const Json* value = json::find(object, "templates");
    if (!value) return out;
    const std::string at = json::member_where(where, "templates");
    json::expect_array(*value, ctx, at);
    if (value->size() > kMaxTemplates)
        ctx.fail(at, "more than " + std::to_string(kMaxTemplates) + " templates (" + std::to_string(value->size()) + ")");
    for (std::size_t t = 0; t < value->size(); ++t) {
        const std::string t_at = at + "[" + std::to_string(t) + "]";
        const Json& points = json::expect_array((*value)[t], ctx, t_at);
        if (points.size() < 2 || points.size() > kMaxTemplatePoints)
            ctx.fail(t_at, "a template has 2 to " + std::to_string(kMaxTemplatePoints) + " points, got " +
                               std::to_string(points.size()));
        std::vector<std::array<double, 6>> path(points.size());
        for (std::size_t k = 0; k < points.size(); ++k) {
            const std::string p_at = t_at + "[" + std::to_string(k) + "]";
            const Json& point = json::expect_array(points[k], ctx, p_at);
            if (point.size() != 6) ctx.fail(p_at, "a template point has 6 numbers, got " + std::to_string(point.size()));
            for (std::size_t c = 0; c < 6; ++c)
                path[k][c] = json::get_finite(point[c], ctx, p_at + "[" + std::to_string(c) + "]");
        }
        out.push_back(std::move(path));
    }
    return out;
}

Constraint read_constraint(const Json& value, const std::string& at, std::size_t roles, const json::Context& ctx);

ActionSpec read_action(const Json& value, std::size_t index, const json::Context& ctx) {
    const std::string at = json::indexed("actions", index);
    json::expect_object(value, ctx, at);
    ActionSpec action;
    action.name = json::get_nonempty_string(json::require(value, "name", ctx, at), ctx, json::member_where(at, "name"));
    const std::string named = json::indexed("actions", index, action.name);
    action.pattern = json::get_nonempty_string(json::require(value, "pattern", ctx, named), ctx,
                                               json::member_where(named, "pattern"));
    action.cyclic = json::optional_bool(value, "cyclic", ctx, named);
    action.in_place = json::optional_bool(value, "in_place", ctx, named);
    action.jumping = json::optional_bool(value, "jumping", ctx, named);
    action.loop = json::optional_bool(value, "loop", ctx, named);
    if (const Json* member = json::find(value, "weight_scale")) {
        const std::string scale = json::optional_string(value, "weight_scale", ctx, named);
        if (scale != "full" && scale != "partial")
            ctx.fail_at(*member, json::member_where(named, "weight_scale"),
                     "is '" + scale + "'; Weight's motion scale is \"partial\" (spine and primary bones, the "
                     "default) or \"full\" (every bone, §5.4.3)");
        action.full_weight_scale = scale == "full";
    }
    if (const Json* clip = json::find(value, "clip")) {
        const std::string clip_at = json::member_where(named, "clip");
        json::expect_object(*clip, ctx, clip_at);
        json::reject_unknown(*clip, {"file", "animation"}, ctx, clip_at);
        ClipRef ref;
        ref.file = json::get_nonempty_string(json::require(*clip, "file", ctx, clip_at), ctx,
                                             json::member_where(clip_at, "file"));
        ref.animation = json::optional_string(*clip, "animation", ctx, clip_at);
        action.clip = std::move(ref);
    }
    action.requires_state = read_state(value, "requires", ctx, named);
    action.sets_state = read_state(value, "sets", ctx, named);
    action.templates = read_templates(value, ctx, named);
    if (const Json* constraints = json::find(value, "constraints")) {
        json::expect_array(*constraints, ctx, json::member_where(named, "constraints"));
        for (std::size_t k = 0; k < constraints->size(); ++k) {
            const std::string c_at = named + ", " + json::indexed("constraints", k);
            Constraint c = read_constraint((*constraints)[k], c_at, 1, ctx);
            if (c.type != Constraint::Type::speed && c.type != Constraint::Type::state)
                ctx.fail(c_at, std::string("an action's own constraints are 'speed' or 'state'; '") +
                                   to_string(c.type) + "' relates two roles and belongs to an interaction");
            action.constraints.push_back(std::move(c));
        }
    }
    action.extra_json = json::collect_extras(value, {"name", "pattern", "cyclic", "in_place", "jumping", "loop", "clip",
                                                     "weight_scale", "requires", "sets", "templates", "constraints"});
    return action;
}

int read_role(const Json& object, std::string_view key, std::size_t roles, const json::Context& ctx,
              const std::string& where) {
    const std::string at = json::member_where(where, key);
    const int role = json::get_small_int(json::require(object, key, ctx, where), ctx, at);
    if (static_cast<std::size_t>(role) >= roles)
        ctx.fail(at, "role index " + std::to_string(role) + " out of range (the interaction has " +
                         std::to_string(roles) + (roles == 1 ? " role)" : " roles)"));
    return role;
}

Constraint read_constraint(const Json& value, const std::string& at, std::size_t roles, const json::Context& ctx) {
    json::expect_object(value, ctx, at);
    Constraint c;
    const std::string type =
        json::get_string(json::require(value, "type", ctx, at), ctx, json::member_where(at, "type"));
    if (type == "distance") {
        json::reject_unknown(value, {"type", "a", "b", "zone", "max"}, ctx, at);
        c.type = Constraint::Type::distance;
        c.a = read_role(value, "a", roles, ctx, at);
        c.b = read_role(value, "b", roles, ctx, at);
        const Json* zone = json::find(value, "zone");
        const Json* max = json::find(value, "max");
        if (zone && max) ctx.fail(at, "give either 'zone' or 'max', not both");
        if (!zone && !max) ctx.fail(at, "missing member 'zone' (intimate, personal, social, public) or 'max' (metres)");
        if (zone) {
            const std::string zone_at = json::member_where(at, "zone");
            const std::string name = json::get_string(*zone, ctx, zone_at);
            for (Zone z : {Zone::intimate, Zone::personal, Zone::social, Zone::public_zone})
                if (name == to_string(z)) c.zone = z;
            if (!c.zone)
                ctx.fail(zone_at, "unknown zone '" + name + "' (expected intimate, personal, social or public)");
        } else {
            const std::string max_at = json::member_where(at, "max");
            const double metres = json::get_finite(*max, ctx, max_at);
            if (!(metres > 0.0)) ctx.fail(max_at, "distance must be positive (got " + json::number(metres) + ")");
            c.max_distance = metres;
        }
    } else if (type == "view") {
        json::reject_unknown(value, {"type", "from", "to", "min_dot"}, ctx, at);
        c.type = Constraint::Type::view;
        c.a = read_role(value, "from", roles, ctx, at);
        c.b = read_role(value, "to", roles, ctx, at);
        c.min_dot = json::get_finite(json::require(value, "min_dot", ctx, at), ctx, json::member_where(at, "min_dot"));
    } else if (type == "mutual_view") {
        json::reject_unknown(value, {"type", "a", "b", "max_dot"}, ctx, at);
        c.type = Constraint::Type::mutual_view;
        c.a = read_role(value, "a", roles, ctx, at);
        c.b = read_role(value, "b", roles, ctx, at);
        c.max_dot = json::get_finite(json::require(value, "max_dot", ctx, at), ctx, json::member_where(at, "max_dot"));
    } else if (type == "state") {
        json::reject_unknown(value, {"type", "role", "requires"}, ctx, at);
        c.type = Constraint::Type::state;
        c.a = read_role(value, "role", roles, ctx, at);
        json::require(value, "requires", ctx, at);
        c.requires_state = read_state(value, "requires", ctx, at);
    } else if (type == "speed") {
        json::reject_unknown(value, {"type", "role", "min", "max"}, ctx, at);
        c.type = Constraint::Type::speed;
        c.a = json::find(value, "role") ? read_role(value, "role", roles, ctx, at) : 0;
        for (const char* key : {"min", "max"})
            if (const Json* v = json::find(value, key)) {
                const std::string v_at = json::member_where(at, key);
                const double speed = json::get_finite(*v, ctx, v_at);
                if (speed < 0.0) ctx.fail(v_at, "a speed is not negative (got " + json::number(speed) + ")");
                (std::string_view(key) == "min" ? c.min_speed : c.max_speed) = speed;
            }
        if (!c.min_speed && !c.max_speed) ctx.fail(at, "missing member 'min' or 'max' (m/s)");
        if (c.min_speed && c.max_speed && *c.min_speed > *c.max_speed)
            ctx.fail(at, "'min' is above 'max'");
    } else {
        ctx.fail(json::member_where(at, "type"),
                 "unknown constraint type '" + type + "' (expected distance, view, mutual_view, state or speed)");
    }
    return c;
}

ContactSpec::End read_contact_end(const Json& value, const std::string& at, std::size_t roles,
                                  const json::Context& ctx) {
    json::expect_object(value, ctx, at);
    json::reject_unknown(value, {"role", "joint"}, ctx, at);
    ContactSpec::End end;
    end.role = read_role(value, "role", roles, ctx, at);
    const Json& joint = json::require(value, "joint", ctx, at);
    const std::string joint_at = json::member_where(at, "joint");
    if (joint.is_array()) {
        if (joint.empty()) ctx.fail(joint_at, "needs at least one joint name");
        for (std::size_t k = 0; k < joint.size(); ++k)
            end.joints.push_back(json::get_nonempty_string(joint[k], ctx, joint_at + "[" + std::to_string(k) + "]"));
    } else {
        end.joints.push_back(json::get_nonempty_string(joint, ctx, joint_at));
    }
    return end;
}

ContactSpec read_contact(const Json& value, const std::string& at, std::size_t roles, const json::Context& ctx) {
    json::expect_object(value, ctx, at);
    json::reject_unknown(value, {"a", "b", "stage", "phase", "target"}, ctx, at);
    ContactSpec c;
    c.a = read_contact_end(json::require(value, "a", ctx, at), json::member_where(at, "a"), roles, ctx);
    c.b = read_contact_end(json::require(value, "b", ctx, at), json::member_where(at, "b"), roles, ctx);
    if (c.a.role == c.b.role) ctx.fail(at, "a contact joins two different roles ('a' and 'b' are both role " +
                                               std::to_string(c.a.role) + ")");
    c.stage = json::optional_string(value, "stage", ctx, at, "execution");
    static constexpr std::array<std::string_view, 5> kStages{"preparation", "anticipation", "execution",
                                                             "follow_through", "transition"};
    if (std::find(kStages.begin(), kStages.end(), c.stage) == kStages.end())
        ctx.fail(json::member_where(at, "stage"), "unknown stage '" + c.stage +
                                                      "' (expected preparation, anticipation, execution, "
                                                      "follow_through or transition)");
    if (const Json* phase = json::find(value, "phase")) {
        c.phase = json::get_finite(*phase, ctx, json::member_where(at, "phase"));
        if (c.phase < 0.0 || c.phase > 1.0)
            ctx.fail(json::member_where(at, "phase"), "must be within [0, 1] (0 = the stage's start, 1 = its end)");
    }
    const std::string target = json::optional_string(value, "target", ctx, at, "mean");
    if (target == "mean")
        c.target = ContactSpec::Target::mean;
    else if (target == "a")
        c.target = ContactSpec::Target::a;
    else if (target == "b")
        c.target = ContactSpec::Target::b;
    else
        ctx.fail(json::member_where(at, "target"),
                 "unknown target '" + target + "' (expected mean, a or b: where the two joints meet)");
    return c;
}

RolePlacement read_placement(const Json& value, const std::string& at, std::size_t roles, const json::Context& ctx) {
    json::expect_object(value, ctx, at);
    json::reject_unknown(value, {"role", "offset", "yaw"}, ctx, at);
    RolePlacement p;
    p.role = read_role(value, "role", roles, ctx, at);
    if (p.role == 0)
        ctx.fail(json::member_where(at, "role"), "role 0 is the reference the others are placed by; place roles 1 and up");
    const Json& offset = json::require(value, "offset", ctx, at);
    const std::string offset_at = json::member_where(at, "offset");
    if (!offset.is_array() || offset.size() != 3)
        ctx.fail(offset_at, "expected [x, y, z] (metres, in role 0's frame: +X left, +Y up, +Z front)");
    for (std::size_t k = 0; k < 3; ++k)
        p.offset[k] = json::get_finite(offset[k], ctx, offset_at + "[" + std::to_string(k) + "]");
    if (const Json* yaw = json::find(value, "yaw")) p.yaw = json::get_finite(*yaw, ctx, json::member_where(at, "yaw"));
    return p;
}

InteractionSpec read_interaction(const Json& value, std::size_t index, const json::Context& ctx) {
    const std::string at = json::indexed("interactions", index);
    json::expect_object(value, ctx, at);
    InteractionSpec interaction;
    interaction.name =
        json::get_nonempty_string(json::require(value, "name", ctx, at), ctx, json::member_where(at, "name"));
    const std::string named = json::indexed("interactions", index, interaction.name);

    const Json& roles = json::require(value, "roles", ctx, named);
    json::expect_array(roles, ctx, json::member_where(named, "roles"));
    if (roles.empty()) ctx.fail(json::member_where(named, "roles"), "an interaction needs at least one role");
    for (std::size_t r = 0; r < roles.size(); ++r) {
        const std::string role_at = named + ", " + json::indexed("roles", r);
        json::expect_object(roles[r], ctx, role_at);
        json::reject_unknown(roles[r], {"action", "pattern", "requires", "sets"}, ctx, role_at);
        RoleSpec role;
        role.action = json::get_nonempty_string(json::require(roles[r], "action", ctx, role_at), ctx,
                                                json::member_where(role_at, "action"));
        role.pattern = json::get_nonempty_string(json::require(roles[r], "pattern", ctx, role_at), ctx,
                                                 json::member_where(role_at, "pattern"));
        role.requires_state = read_state(roles[r], "requires", ctx, role_at);
        role.sets_state = read_state(roles[r], "sets", ctx, role_at);
        interaction.roles.push_back(std::move(role));
    }
    if (const Json* constraints = json::find(value, "constraints")) {
        json::expect_array(*constraints, ctx, json::member_where(named, "constraints"));
        for (std::size_t k = 0; k < constraints->size(); ++k)
            interaction.constraints.push_back(
                read_constraint((*constraints)[k], named + ", " + json::indexed("constraints", k), roles.size(), ctx));
    }
    if (const Json* contacts = json::find(value, "contacts")) {
        json::expect_array(*contacts, ctx, json::member_where(named, "contacts"));
        for (std::size_t k = 0; k < contacts->size(); ++k)
            interaction.contacts.push_back(
                read_contact((*contacts)[k], named + ", " + json::indexed("contacts", k), roles.size(), ctx));
    }
    if (const Json* placement = json::find(value, "placement")) {
        const std::string placement_at = json::member_where(named, "placement");
        json::expect_array(*placement, ctx, placement_at);
        for (std::size_t k = 0; k < placement->size(); ++k) {
            const std::string place_at = named + ", " + json::indexed("placement", k);
            RolePlacement p = read_placement((*placement)[k], place_at, roles.size(), ctx);
            for (const RolePlacement& q : interaction.placement)
                if (q.role == p.role) ctx.fail(place_at, "role " + std::to_string(p.role) + " is placed twice");
            interaction.placement.push_back(p);
        }
        if (interaction.placement.size() + 1 != roles.size())
            ctx.fail(placement_at, "places " + std::to_string(interaction.placement.size()) + " of the " +
                                       std::to_string(roles.size() - 1) +
                                       " roles after role 0 (each of them needs its place)");
    }
    interaction.method = json::optional_string(value, "method", ctx, named, "");
    if (!interaction.method.empty() && interaction.method != "contacts" && interaction.method != "placement")
        ctx.fail(json::member_where(named, "method"),
                 "unknown method '" + interaction.method + "' (expected contacts or placement)");
    if (interaction.method == "placement" && interaction.placement.empty())
        ctx.fail(json::member_where(named, "method"), "method 'placement' needs the interaction's 'placement'");
    const std::string combine = json::optional_string(value, "combine", ctx, named, "all");
    if (combine != "all" && combine != "any")
        ctx.fail(json::member_where(named, "combine"), "unknown combination '" + combine + "' (expected all or any)");
    interaction.any_constraint = combine == "any";
    interaction.extra_json =
        json::collect_extras(value, {"name", "roles", "constraints", "contacts", "placement", "method", "combine"});
    return interaction;
}

Json state_json(const std::map<std::string, bool>& state) {
    Json out = Json::object();
    for (const auto& [name, flag] : state)
        out[name] = flag;
    return out;
}

Json constraint_json(const Constraint& c) {
    Json out = Json::object();
    out["type"] = to_string(c.type);
    switch (c.type) {
    case Constraint::Type::distance:
        out["a"] = c.a;
        out["b"] = c.b;
        if (c.zone)
            out["zone"] = to_string(*c.zone);
        else if (c.max_distance)
            out["max"] = *c.max_distance;
        break;
    case Constraint::Type::view:
        out["from"] = c.a;
        out["to"] = c.b;
        out["min_dot"] = c.min_dot;
        break;
    case Constraint::Type::mutual_view:
        out["a"] = c.a;
        out["b"] = c.b;
        out["max_dot"] = c.max_dot;
        break;
    case Constraint::Type::state:
        out["role"] = c.a;
        out["requires"] = state_json(c.requires_state);
        break;
    case Constraint::Type::speed:
        out["role"] = c.a;
        if (c.min_speed) out["min"] = *c.min_speed;
        if (c.max_speed) out["max"] = *c.max_speed;
        break;
    }
    return out;
}

} // namespace

Library parse_library(std::string_view text, const std::string& source) {
    reject_foreign_file(text, source, "an smd-library/1 action library (JSON)");
    const json::Document document = json::parse_located(text, source);
    const json::Context ctx(document);
    const Json& doc = document.root;
    json::check_format(doc, ctx, kLibraryFormat);
    Library library;
    if (const Json* actions = json::find(doc, "actions")) {
        json::expect_array(*actions, ctx, "member 'actions'");
        std::map<std::string, std::size_t> seen;
        for (std::size_t i = 0; i < actions->size(); ++i) {
            ActionSpec action = read_action((*actions)[i], i, ctx);
            const auto [it, inserted] = seen.emplace(action.name, i);
            if (!inserted)
                ctx.fail(json::indexed("actions", i, action.name), "duplicate action name '" + action.name +
                                                                       "' (also actions[" + std::to_string(it->second) +
                                                                       "])");
            library.actions.push_back(std::move(action));
        }
    }
    if (const Json* interactions = json::find(doc, "interactions")) {
        json::expect_array(*interactions, ctx, "member 'interactions'");
        std::map<std::string, std::size_t> seen;
        for (std::size_t i = 0; i < interactions->size(); ++i) {
            InteractionSpec interaction = read_interaction((*interactions)[i], i, ctx);
            const auto [it, inserted] = seen.emplace(interaction.name, i);
            if (!inserted)
                ctx.fail(json::indexed("interactions", i, interaction.name),
                         "duplicate interaction name '" + interaction.name + "' (also interactions[" +
                             std::to_string(it->second) + "])");
            library.interactions.push_back(std::move(interaction));
        }
    }
    library.initial_state = read_state(doc, "initial_state", ctx, "library");
    library.extra_json = json::collect_extras(doc, {"format", "actions", "interactions", "initial_state"});
    return library;
}

Library read_library(const std::string& path) { return parse_library(internal::FileText(path).view(), display_name(path)); }

std::string format_library(const Library& library) {
    Json doc = Json::object();
    doc["format"] = kLibraryFormat;
    Json actions = Json::array();
    for (const ActionSpec& action : library.actions) {
        Json a = Json::object();
        a["name"] = action.name;
        a["pattern"] = action.pattern;
        // The three §4.1.2 flags are always written, so that a person editing the file sees them.
        a["cyclic"] = action.cyclic;
        a["in_place"] = action.in_place;
        a["jumping"] = action.jumping;
        if (action.loop) a["loop"] = true;
        if (action.full_weight_scale) a["weight_scale"] = "full";
        if (action.clip) {
            Json clip = Json::object();
            clip["file"] = action.clip->file;
            if (!action.clip->animation.empty()) clip["animation"] = action.clip->animation;
            a["clip"] = std::move(clip);
        }
        if (!action.requires_state.empty()) a["requires"] = state_json(action.requires_state);
        if (!action.sets_state.empty()) a["sets"] = state_json(action.sets_state);
        if (!action.constraints.empty()) {
            Json constraints = Json::array();
            for (const Constraint& c : action.constraints)
                constraints.push_back(constraint_json(c));
            a["constraints"] = std::move(constraints);
        }
        if (!action.templates.empty()) {
            Json templates = Json::array();
            for (const auto& path : action.templates) {
                Json points = Json::array();
                for (const auto& point : path) {
                    Json p = Json::array();
                    for (const double c : point) p.push_back(std::round(c * 1e5) / 1e5);
                    points.push_back(std::move(p));
                }
                templates.push_back(std::move(points));
            }
            a["templates"] = std::move(templates);
        }
        json::merge_extras(a, action.extra_json, "action '" + action.name + "' extra_json");
        actions.push_back(std::move(a));
    }
    doc["actions"] = std::move(actions);
    if (!library.initial_state.empty()) doc["initial_state"] = state_json(library.initial_state);
    if (!library.interactions.empty()) {
        Json interactions = Json::array();
        for (const InteractionSpec& interaction : library.interactions) {
            Json i = Json::object();
            i["name"] = interaction.name;
            Json roles = Json::array();
            for (const RoleSpec& role : interaction.roles) {
                Json r = Json{{"action", role.action}, {"pattern", role.pattern}};
                if (!role.requires_state.empty()) r["requires"] = state_json(role.requires_state);
                if (!role.sets_state.empty()) r["sets"] = state_json(role.sets_state);
                roles.push_back(std::move(r));
            }
            i["roles"] = std::move(roles);
            if (!interaction.constraints.empty()) {
                Json constraints = Json::array();
                for (const Constraint& c : interaction.constraints)
                    constraints.push_back(constraint_json(c));
                i["constraints"] = std::move(constraints);
            }
            if (!interaction.contacts.empty()) {
                Json contacts = Json::array();
                for (const ContactSpec& c : interaction.contacts) {
                    auto end = [](const ContactSpec::End& e) {
                        return Json{{"role", e.role},
                                    {"joint", e.joints.size() == 1 ? Json(e.joints.front()) : Json(e.joints)}};
                    };
                    contacts.push_back(Json{{"a", end(c.a)},
                                            {"b", end(c.b)},
                                            {"stage", c.stage},
                                            {"phase", c.phase},
                                            {"target", to_string(c.target)}});
                }
                i["contacts"] = std::move(contacts);
            }
            if (!interaction.placement.empty()) {
                Json placement = Json::array();
                for (const RolePlacement& p : interaction.placement)
                    placement.push_back(Json{{"role", p.role}, {"offset", p.offset}, {"yaw", p.yaw}});
                i["placement"] = std::move(placement);
            }
            if (!interaction.method.empty()) i["method"] = interaction.method;
            if (interaction.any_constraint) i["combine"] = "any";
            json::merge_extras(i, interaction.extra_json, "interaction '" + interaction.name + "' extra_json");
            interactions.push_back(std::move(i));
        }
        doc["interactions"] = std::move(interactions);
    }
    json::merge_extras(doc, library.extra_json, "library extra_json");
    return json::pretty(doc, 0, true) + "\n";
}

void write_library(const Library& library, const std::string& path) {
    write_text_atomic(path, format_library(library));
}

} // namespace smd
