// Scenario format v1: JSON in and out. All nlohmann_json use of the scenario area is here.
#include "hgaplan/errors.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>
#include <variant>

namespace hgaplan {
namespace {

using nlohmann::json;

/// Maximum nesting of arrays and objects accepted (format v1 needs 4).
constexpr int max_depth = 32;

std::string type_name(const json& v) {
    switch (v.type()) {
        case json::value_t::null: return "null";
        case json::value_t::boolean: return "a boolean";
        case json::value_t::string: return "a string";
        case json::value_t::array: return "an array";
        case json::value_t::object: return "an object";
        case json::value_t::number_float:
        case json::value_t::number_integer:
        case json::value_t::number_unsigned: return "a number";
        default: return "an unsupported value";
    }
}

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw ScenarioError(where + ": " + what); }


void expect_object(const json& v, const std::string& where, const std::set<std::string>& allowed,
                   const std::set<std::string>& required = {}) {
    if (!v.is_object()) fail(where.empty() ? "document" : where, "expected an object, got " + type_name(v));
    const std::string prefix = where.empty() ? "" : where + ".";
    for (auto it = v.begin(); it != v.end(); ++it) {
        if (!allowed.count(it.key())) {
            std::string known;
            for (const std::string& k : allowed) known += (known.empty() ? "" : ", ") + k;
            // An empty key would make the message start with ": "; quote it.
            fail(prefix + (it.key().empty() ? "\"\"" : printable(it.key(), Escape::control)), "unknown key (expected one of: " + known + ")");
        }
    }
    for (const std::string& key : required) {
        if (!v.contains(key)) fail(prefix + key, "missing required key");
    }
}

double number(const json& v, const std::string& where) {
    if (!v.is_number()) fail(where, "expected a number, got " + type_name(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(where, "must be a finite number");
    if (std::abs(x) > ScenarioLimits::max_magnitude) {
        std::ostringstream s;
        s << "magnitude " << x << " is too large (at most 1e9)";
        fail(where, s.str());
    }
    return x;
}

std::uint64_t whole_number(const json& v, const std::string& where, std::uint64_t max_value) {
    if (v.is_number_unsigned()) {
        const auto x = v.get<std::uint64_t>();
        if (x > max_value) fail(where, "must be at most " + std::to_string(max_value) + ", got " + std::to_string(x));
        return x;
    }
    if (v.is_number_integer()) fail(where, "must not be negative, got " + std::to_string(v.get<std::int64_t>()));
    if (v.is_number_float()) {
        const double x = v.get<double>();
        // Compare with 2^64 before casting: static_cast<double>(UINT64_MAX) rounds up to 2^64, so
        // `x <= max_value` would let 2^64 through and the cast (undefined) would give 0.
        constexpr double two_to_64 = 18446744073709551616.0;
        if (std::isfinite(x) && x >= 0 && std::floor(x) == x) {
            if (x < two_to_64 && static_cast<std::uint64_t>(x) <= max_value) return static_cast<std::uint64_t>(x);
            fail(where, "must be at most " + std::to_string(max_value) + ", got " + v.dump());
        }
        fail(where, "expected a whole number, got " + v.dump());
    }
    fail(where, "expected a whole number, got " + type_name(v));
}

Vec2 point(const json& v, const std::string& where) {
    if (!v.is_array() || v.size() != 2) fail(where, "expected a point [x, y], got " + (v.is_array() ? "an array of " + std::to_string(v.size()) : type_name(v)));
    return {number(v[0], where + "[0]"), number(v[1], where + "[1]")};
}

std::vector<double> numbers(const json& v, const std::string& where, std::size_t max_size) {
    if (!v.is_array()) fail(where, "expected an array of numbers, got " + type_name(v));
    if (v.size() > max_size) fail(where, "has " + std::to_string(v.size()) + " entries, at most " + std::to_string(max_size) + " are supported");
    std::vector<double> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(number(v[i], where + "[" + std::to_string(i) + "]"));
    return out;
}

std::string text(const json& v, const std::string& where) {
    if (!v.is_string()) fail(where, "expected a string, got " + type_name(v));
    return v.get<std::string>();
}

bool boolean(const json& v, const std::string& where) {
    if (!v.is_boolean()) fail(where, "expected true or false, got " + type_name(v));
    return v.get<bool>();
}

/// Line and column (1-based) of a byte offset, for parse errors.
std::string position(const std::string& text, std::size_t byte) {
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}


json parse_json(const std::string& text, const std::string& what) {
    if (text.size() > ScenarioLimits::max_document_bytes) {
        throw ScenarioError(what + ": document of " + std::to_string(text.size()) + " bytes is larger than the 64 MiB limit");
    }
    // The callback bounds nesting so that a hostile document cannot exhaust the stack.
    const json::parser_callback_t limit_depth = [&](int depth, json::parse_event_t, json&) {
        if (depth > max_depth) throw ScenarioError(what + ": nesting deeper than " + std::to_string(max_depth) + " levels");
        return true;
    };
    try {
        return json::parse(text, limit_depth);
    } catch (const json::parse_error& e) {
        // e.what() is "[json.exception.parse_error.101] parse error at line 1, column 2: ..."; keep the reason only.
        std::string reason = e.what();
        const auto colon = reason.find(": ", reason.find("parse error"));
        if (colon != std::string::npos) reason = reason.substr(colon + 2);
        throw ScenarioError(what + ": malformed JSON at " + position(text, e.byte == 0 ? 0 : e.byte - 1) + ": " +
                            printable(reason, Escape::hex));
    } catch (const json::exception& e) {
        // Number overflow (1e400) and invalid UTF-8 surface here, without a position.
        std::string reason = e.what();
        const auto bracket = reason.find("] ");
        if (bracket != std::string::npos) reason = reason.substr(bracket + 2);
        throw ScenarioError(what + ": " + printable(reason, Escape::hex));
    }
}

/// One option's value from the "planner" block, converted as its record's type says. Whole
/// numbers are bounded by the record's upper limit here (a huge number would not fit the field);
/// every other limit is checked by validate().
OptionValue option_value(const OptionRecord& r, const json& x, const std::string& at) {
    switch (r.type) {
        case OptionType::boolean: return boolean(x, at);
        case OptionType::whole: return whole_number(x, at, r.whole_upper);
        case OptionType::real:
            if (r.optional && x.is_null()) return std::monostate{};
            return number(x, at);
        case OptionType::choice: {
            const std::string name = text(x, at);
            if (const std::string* c = r.find_choice(name)) return *c;
            fail(at, "expected " + r.choices_text() + ", got \"" + printable(name, Escape::control) + "\"");
        }
    }
    fail(at, "unsupported option type");
}

void read_options(PlannerOptions& o, const json& v, const std::string& where) {
    static const std::set<std::string> keys = [] {
        std::set<std::string> names;
        for (const OptionRecord& r : option_table()) names.insert(r.name);
        return names;
    }();
    expect_object(v, where, keys);
    const std::string p = where + ".";
    for (auto it = v.begin(); it != v.end(); ++it) {
        const OptionRecord& r = *find_option(it.key());
        r.set(o, option_value(r, it.value(), p + it.key()));
    }
}

json options_json(const PlannerOptions& o) {
    json out = json::object();
    for (const OptionRecord& r : option_table()) {
        const OptionValue v = r.get(o);
        std::visit(
            [&](const auto& x) {
                using T = std::decay_t<decltype(x)>;
                if constexpr (std::is_same_v<T, std::monostate>) out[r.name] = nullptr;
                else out[r.name] = x;
            },
            v);
    }
    return out;
}

/// robot.max_velocity or robot.max_acceleration: one number for every joint, or an array of 1 or
/// k numbers, expanded to k. Whether each is > 0 is checked by validate(), by index; a bare number
/// is checked here, where its message can name the field without an index.
std::vector<double> joint_rate_limits(const json& v, const std::string& where, const std::string& what, std::size_t k) {
    if (v.is_number()) {
        const double x = number(v, where);
        if (!(x > 0)) {
            std::ostringstream s;
            s << "the " << what << " limit of every joint must be a finite number > 0, got " << x;
            fail(where, s.str());
        }
        return std::vector<double>(k, x);
    }
    if (!v.is_array()) fail(where, "expected a number or an array of numbers (one per joint), got " + type_name(v));
    if (v.size() != 1 && v.size() != k)
        fail(where, "expected 1 or " + std::to_string(k) + " values, got " + std::to_string(v.size()));
    std::vector<double> out = numbers(v, where, ScenarioLimits::max_links);
    if (out.size() == 1) out.assign(k, out.front());
    return out;
}

Scenario read_scenario(const json& doc) {
    expect_object(doc, "", {"name", "workspace", "obstacles", "robot", "start", "goal", "goal_configuration", "planner", "format"},
                  {"workspace", "robot", "start", "goal"});
    Scenario s;
    if (doc.contains("format") && whole_number(doc["format"], "format", 1000) != 1) {
        fail("format", "only scenario format 1 is supported");
    }
    if (doc.contains("name")) s.name = text(doc["name"], "name");

    const json& ws = doc["workspace"];
    expect_object(ws, "workspace", {"bounds"}, {"bounds"});
    const std::vector<double> b = numbers(ws["bounds"], "workspace.bounds", 4);
    if (b.size() != 4) fail("workspace.bounds", "expected [xmin, ymin, xmax, ymax], got " + std::to_string(b.size()) + " numbers");
    s.workspace.bounds = {b[0], b[1], b[2], b[3]};

    if (doc.contains("obstacles")) {
        const json& obstacles = doc["obstacles"];
        if (!obstacles.is_array()) fail("obstacles", "expected an array of obstacles, got " + type_name(obstacles));
        if (obstacles.size() > ScenarioLimits::max_obstacles) {
            fail("obstacles", "has " + std::to_string(obstacles.size()) + " obstacles, at most " +
                                  std::to_string(ScenarioLimits::max_obstacles) + " are supported");
        }
        std::size_t total = 0;
        for (std::size_t i = 0; i < obstacles.size(); ++i) {
            const std::string where = "obstacles[" + std::to_string(i) + "]";
            const json& o = obstacles[i];
            expect_object(o, where, {"name", "vertices"}, {"vertices"});
            Polygon polygon;
            if (o.contains("name")) polygon.name = text(o["name"], where + ".name");
            const std::string label = polygon.name.empty() ? where : where + " (\"" + printable(polygon.name, Escape::control) + "\")";
            const json& vs = o["vertices"];
            if (!vs.is_array()) fail(label + ".vertices", "expected an array of points, got " + type_name(vs));
            if (vs.size() > ScenarioLimits::max_vertices_per_obstacle) {
                fail(label + ".vertices", "has " + std::to_string(vs.size()) + " vertices, at most " +
                                              std::to_string(ScenarioLimits::max_vertices_per_obstacle) + " are supported");
            }
            total += vs.size();
            if (total > ScenarioLimits::max_total_vertices) {
                fail("obstacles", "more than " + std::to_string(ScenarioLimits::max_total_vertices) +
                                      " vertices in all are not supported");
            }
            for (std::size_t j = 0; j < vs.size(); ++j) {
                polygon.vertices.push_back(point(vs[j], label + ".vertices[" + std::to_string(j) + "]"));
            }
            s.workspace.obstacles.push_back(std::move(polygon));
        }
    }

    const json& r = doc["robot"];
    expect_object(r, "robot", {"base", "links", "width", "joint_limits", "self_collision", "max_velocity", "max_acceleration"},
                  {"links"});
    if (r.contains("base")) s.robot.base = point(r["base"], "robot.base");
    s.robot.links = numbers(r["links"], "robot.links", ScenarioLimits::max_links);
    if (r.contains("width")) s.robot.width = number(r["width"], "robot.width");
    if (r.contains("self_collision")) s.robot.self_collision = boolean(r["self_collision"], "robot.self_collision");
    const std::size_t k = s.robot.links.size();
    if (r.contains("joint_limits")) {
        const json& lim = r["joint_limits"];
        if (!lim.is_array()) fail("robot.joint_limits", "expected [[lo, hi]] or one [lo, hi] per joint, got " + type_name(lim));
        if (lim.size() != 1 && lim.size() != k) {
            fail("robot.joint_limits", "has " + std::to_string(lim.size()) + " entries; expected 1 (for all joints) or " +
                                           std::to_string(k) + " (one per joint)");
        }
        for (std::size_t i = 0; i < lim.size(); ++i) {
            const std::string where = "robot.joint_limits[" + std::to_string(i) + "]";
            const json& e = lim[i];
            if (!e.is_array() || e.size() != 2) fail(where, "expected [lo, hi]");
            s.robot.limits.push_back({number(e[0], where + "[0]"), number(e[1], where + "[1]")});
        }
        if (s.robot.limits.size() == 1 && k > 1) s.robot.limits.assign(k, s.robot.limits.front());
    } else {
        s.robot.limits.assign(k, JointLimit{});
    }
    if (r.contains("max_velocity")) s.robot.max_velocity = joint_rate_limits(r["max_velocity"], "robot.max_velocity", "velocity", k);
    if (r.contains("max_acceleration"))
        s.robot.max_acceleration = joint_rate_limits(r["max_acceleration"], "robot.max_acceleration", "acceleration", k);

    s.start = numbers(doc["start"], "start", ScenarioLimits::max_links);
    s.goal = point(doc["goal"], "goal");
    if (doc.contains("goal_configuration") && !doc["goal_configuration"].is_null())
        s.goal_configuration = numbers(doc["goal_configuration"], "goal_configuration", ScenarioLimits::max_links);
    if (doc.contains("planner")) read_options(s.options, doc["planner"], "planner");
    return s;
}

}  // namespace

Scenario parse_scenario(const std::string& json_text) {
    Scenario s = read_scenario(parse_json(json_text, "scenario"));
    validate_scenario(s);
    return s;
}

namespace {

// The file's text, or a ScenarioError naming the path.
std::string read_text_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ScenarioError(path + ": cannot open the file");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

// `parse` of the file's text; its errors name the path first ("s.json: obstacles[1]: ...").
template <class Parse>
auto load_file(const std::string& path, Parse parse) -> decltype(parse(std::string())) {
    const std::string text = read_text_file(path);
    try {
        return parse(text);
    } catch (const ScenarioError& e) {
        throw ScenarioError(path + ": " + e.what());
    }
}

}  // namespace

Scenario load_scenario(const std::string& path) { return load_file(path, parse_scenario); }

Problem parse_problem(const std::string& json_text) {
    return Problem(read_scenario(parse_json(json_text, "scenario")));
}

Problem load_problem(const std::string& path) { return load_file(path, parse_problem); }

void apply_planner_options(PlannerOptions& options, const std::string& json_object_text, const std::string& context) {
    PlannerOptions updated = options;
    read_options(updated, parse_json(json_object_text, context), context);
    updated.validate();
    options = updated;
}

std::string planner_options_to_json(const PlannerOptions& options) { return options_json(options).dump(); }

std::string scenario_to_json(const Scenario& s) {
    json obstacles = json::array();
    for (const Polygon& p : s.workspace.obstacles) {
        json vs = json::array();
        for (const Vec2& v : p.vertices) vs.push_back({v.x(), v.y()});
        obstacles.push_back({{"name", p.name}, {"vertices", vs}});
    }
    json limits = json::array();
    for (const JointLimit& l : s.robot.limits) limits.push_back({l.lo, l.hi});
    json robot{{"base", {s.robot.base.x(), s.robot.base.y()}},
               {"links", s.robot.links},
               {"width", s.robot.width},
               {"joint_limits", limits},
               {"self_collision", s.robot.self_collision}};
    if (!s.robot.max_velocity.empty()) robot["max_velocity"] = s.robot.max_velocity;
    if (!s.robot.max_acceleration.empty()) robot["max_acceleration"] = s.robot.max_acceleration;
    json planner = options_json(s.options);
    // Unset optionals are omitted so the document reads back to the same options.
    for (const OptionRecord& r : option_table()) {
        if (r.optional && planner[r.name].is_null()) planner.erase(r.name);
    }
    const Bounds& b = s.workspace.bounds;
    json doc{{"name", s.name},
             {"workspace", {{"bounds", {b.xmin, b.ymin, b.xmax, b.ymax}}}},
             {"obstacles", obstacles},
             {"robot", robot},
             {"start", s.start},
             {"goal", {s.goal.x(), s.goal.y()}},
             {"planner", planner}};
    if (s.goal_configuration) doc["goal_configuration"] = *s.goal_configuration;
    return doc.dump(2);
}

}  // namespace hgaplan
