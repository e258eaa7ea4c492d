// The option table: every planner option's one record (name, type, range, default, text), and
// the validation and documentation driven by it. Reading and writing JSON is in
// scenario/parse.cpp, the flags in cpp/app/, both from this table.
#include "hgaplan/options/options.hpp"

#include "hgaplan/errors.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace hgaplan {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// Accessors: a field of PlannerOptions, or of one of its stage structs, and so the option's
// stage (the struct whose validate() checks it).
template <auto Field>
struct Top {
    static constexpr OptionStage stage = OptionStage::planner;
    static auto& ref(PlannerOptions& o) { return o.*Field; }
    static const auto& get(const PlannerOptions& o) { return o.*Field; }
};
template <OptionStage S, auto Stage, auto Field>
struct Nested {
    static constexpr OptionStage stage = S;
    static auto& ref(PlannerOptions& o) { return (o.*Stage).*Field; }
    static const auto& get(const PlannerOptions& o) { return (o.*Stage).*Field; }
};
template <auto Field>
using Genetic = Nested<OptionStage::genetic, &PlannerOptions::genetic, Field>;
template <auto Field>
using Global = Nested<OptionStage::global, &PlannerOptions::global, Field>;

OptionRecord base(const char* name, OptionType type, OptionStage stage, const char* summary, const char* description) {
    OptionRecord r{};
    r.name = name;
    r.type = type;
    r.stage = stage;
    r.summary = summary;
    r.description = description;
    return r;
}

template <class A>
OptionRecord boolean(const char* name, const char* summary, const char* description) {
    OptionRecord r = base(name, OptionType::boolean, A::stage, summary, description);
    r.metavar = "true|false";
    r.get = [](const PlannerOptions& o) -> OptionValue { return A::get(o); };
    r.set = [](PlannerOptions& o, const OptionValue& v) { A::ref(o) = std::get<bool>(v); };
    return r;
}

template <class A>
OptionRecord whole(const char* name, std::uint64_t lower, std::uint64_t upper, const char* summary,
                   const char* description, const char* range_note = nullptr) {
    OptionRecord r = base(name, OptionType::whole, A::stage, summary, description);
    r.metavar = "N";
    r.whole_lower = lower;
    r.whole_upper = upper;
    r.range_note = range_note;
    r.get = [](const PlannerOptions& o) -> OptionValue { return static_cast<std::uint64_t>(A::get(o)); };
    r.set = [](PlannerOptions& o, const OptionValue& v) {
        using T = std::decay_t<decltype(A::get(o))>;
        A::ref(o) = static_cast<T>(std::get<std::uint64_t>(v));
    };
    return r;
}

template <class A>
OptionRecord real(const char* name, double lower, bool lower_open, double upper, const char* summary,
                  const char* description) {
    OptionRecord r = base(name, OptionType::real, A::stage, summary, description);
    r.metavar = "X";
    r.lower = lower;
    r.lower_open = lower_open;
    r.upper = upper;
    r.get = [](const PlannerOptions& o) -> OptionValue { return A::get(o); };
    r.set = [](PlannerOptions& o, const OptionValue& v) { A::ref(o) = std::get<double>(v); };
    return r;
}

/// An optional real: unset is std::monostate.
template <class A>
OptionRecord optional_real(const char* name, double lower, bool lower_open, const char* unset_meaning,
                           const char* metavar, const char* summary, const char* description) {
    OptionRecord r = base(name, OptionType::real, A::stage, summary, description);
    r.metavar = metavar;
    r.lower = lower;
    r.lower_open = lower_open;
    r.upper = inf;
    r.optional = true;
    r.unset_meaning = unset_meaning;
    r.get = [](const PlannerOptions& o) -> OptionValue {
        const std::optional<double>& v = A::get(o);
        if (v) return *v;
        return std::monostate{};
    };
    r.set = [](PlannerOptions& o, const OptionValue& v) {
        if (std::holds_alternative<std::monostate>(v)) A::ref(o).reset();
        else A::ref(o) = std::get<double>(v);
    };
    return r;
}

/// An enum E with values 0 .. count-1 named by to_string(E).
template <class A, class E>
OptionRecord choice(const char* name, int count, const char* summary, const char* description,
                    std::vector<std::pair<std::string, std::string>> aliases = {}) {
    OptionRecord r = base(name, OptionType::choice, A::stage, summary, description);
    for (int i = 0; i < count; ++i) r.choices.emplace_back(to_string(static_cast<E>(i)));
    for (const std::string& c : r.choices) r.metavar += (r.metavar.empty() ? "" : "|") + c;
    r.aliases = std::move(aliases);
    r.get = [](const PlannerOptions& o) -> OptionValue { return std::string(to_string(A::get(o))); };
    r.set = [name, count](PlannerOptions& o, const OptionValue& v) {
        const std::string& s = std::get<std::string>(v);
        for (int i = 0; i < count; ++i) {
            if (s == to_string(static_cast<E>(i))) {
                A::ref(o) = static_cast<E>(i);
                return;
            }
        }
        throw ScenarioError(std::string("planner.") + name + ": unknown choice \"" + s + "\"");
    };
    return r;
}

std::vector<OptionRecord> make_table() {
    using P = PlannerOptions;
    using G = GeneticOptions;
    return {
        choice<Genetic<&G::mode>, GaMode>("mode", 2,
                                          "seed each IG from the previous one (hga) or randomly (conventional)",
                                          "`\"hga\"`: IG_i's population seeded from IG_{i-1}'s last generation; "
                                          "`\"conventional\"`: random for every IG"),
        whole<Genetic<&G::population>>("population", 2, 100000, "individuals per generation",
                                       "individuals per generation"),
        whole<Genetic<&G::max_generations>>("max_generations", 1, 100000000, "generations allowed per IG",
                                            "generations per IG before it is given up"),
        real<Genetic<&G::inherit_fraction>>(
            "inherit_fraction", 0.0, false, 1.0, "share of the previous IG's population that seeds the next (hga)",
            "share of IG_{i-1}'s last generation (best first) seeding IG_i (the paper's 10%)"),
        real<Genetic<&G::mutation_rate_base>>(
            "mutation_rate_base", 0.0, false, 1.0, "mutation probability of the base joint",
            "mutation probability of the base gene; the probability is linear from base to tip"),
        real<Genetic<&G::mutation_rate_tip>>(
            "mutation_rate_tip", 0.0, false, 1.0, "mutation probability of the distal joint",
            "mutation probability of the distal gene; the probability is linear from base to tip"),
        real<Genetic<&G::mutation_step>>("mutation_step", 0.0, true, inf, "standard deviation of a mutation, radians",
                                         "standard deviation of a mutation's angle change, radians"),
        real<Genetic<&G::crossover_rate>>("crossover_rate", 0.0, false, 1.0,
                                          "probability that a pair of parents exchanges genes",
                                          "probability that a pair of parents exchanges same-position genes"),
        real<Genetic<&G::punishment>>("punishment", 1.0, false, inf,
                                      "V_max, the fitness factor of an invalid chromosome",
                                      "the paper's V_max, the fitness factor of an invalid chromosome"),
        optional_real<Genetic<&G::goal_tolerance>>("goal_tolerance", 0.0, true, "2% of the shortest link", "X",
                                                   "distance at which an IG counts as reached",
                                                   "end-effector distance at which an IG counts as reached"),
        whole<Genetic<&G::seed>>("seed", 0, std::numeric_limits<std::uint64_t>::max(), "master seed",
                                 "master seed; results are bit-identical for any thread count"),
        whole<Genetic<&G::threads>>("threads", 0, 1024, "worker threads, 0 = all cores (results do not depend on it)",
                                    "fitness-evaluation threads, 0 = all cores", "0 = all cores"),
        real<Genetic<&G::smoothness_weight>>(
            "smoothness_weight", 0.0, false, inf, "weight of the joint change added to the fitness (0 = the paper's)",
            "adds weight x joint change from the previous configuration to F (our extension)"),
        boolean<Genetic<&G::seed_from_start>>(
            "seed_from_start", "hga: seed IG 1 from the start configuration (needed for 25+ links)",
            "hga: IG_1's population starts from the start configuration and perturbed copies of it "
            "(`inherit_fraction` of it); false = the paper's random IG_1. Long arms (25+ links) need it: their random "
            "chains are almost never valid (our extension)"),
        boolean<Genetic<&G::shift_inherited>>(
            "shift_inherited", "hga: add inherited chromosomes moved toward the new IG (Jacobian)",
            "hga: the population also holds copies of the seeded chromosomes moved onto the new IG by "
            "damped-least-squares steps of the arm's Jacobian; false = the paper's plain copies (our extension)"),
        boolean<Top<&P::body_guidance>>(
            "body_guidance", "hga: plan for the whole arm (a body-aware route, backbone guidance)",
            "hga: plan for the whole arm, not only its tip: a route the body can follow within its reach, each IG's "
            "backbone as a fitness term and fitted seeds, and an IG no posture can reach fails at once; false = the "
            "paper's tip-only global planner (our extension, see below)"),
        boolean<Top<&P::base_cut>>(
            "base_cut", "hga: body routes keep off the base joint's cut where they can",
            "hga with body_guidance: the route and the body's backbones keep off a slit from the base along the "
            "direction the first link can never point in (the middle of the directions outside its limits), where "
            "such a route exists: a tip swept round the base past that direction leaves the arm wound round the base; "
            "false = routes that ignore the base joint's range (our extension, see below)"),
        real<Genetic<&G::approach_rate>>(
            "approach_rate", 0.0, false, 1.0, "probability that an offspring is moved toward the IG (Jacobian)",
            "probability that an offspring is moved onto the IG by the same steps after mutation, both modes; 0 = the "
            "paper's operators (our extension)"),
        whole<Top<&P::backtracks>>(
            "backtracks", 0, 100000, "re-solves of a previous IG allowed when an IG is not reached (0 = none)",
            "budget per plan of backtracking steps: an IG not reached sends the planner back to solve the previous IG "
            "again from a fresh population; 0 = the paper's single pass (our extension)"),
        whole<Top<&P::goal_postures>>(
            "goal_postures", 0, 1000, "hga: goal postures to plan back from when the chain fails (0 = none)",
            "hga: when the chain from the start fails, search up to this many valid postures on the goal and plan "
            "chains back from them until one certified motion joins them to it; 0 = the paper's single chain (our "
            "extension, see below)"),
        whole<Top<&P::routes>>(
            "routes", 1, 16, "hga: body routes of other classes to try when the chain fails (1 = one route)",
            "hga with body_guidance: when the chain from the start fails, plan it again on body routes of other "
            "homotopy classes, up to this many routes in all, before the goal postures; 1 = the one route (our "
            "extension, see below)"),
        choice<Genetic<&G::collision_check>, CollisionCheck>(
            "collision_check", 2, "check the motion to each configuration too, or the configuration alone",
            "`\"motion\"`: the configuration and the certified straight motion to it; `\"configuration\"`: the paper's "
            "check"),
        whole<Genetic<&G::stall_window>>(
            "stall_window", 0, 100000000, "give an IG up when it stalls over this many generations (0 = never)",
            "generations (at least 5 per link) over which a stalled IG is given up before `max_generations`: its "
            "nearest valid chromosome, more than three tolerances off, came less than 2% nearer, or none was valid for "
            "two windows; 0 = the paper's fixed budget (our extension)"),
        optional_real<Global<&GlobalOptions::ig_spacing>>("ig_spacing", 0.0, true, "half the mean link length", "X",
                                                          "spacing of the IGs along the route",
                                                          "spacing of the IGs along the route"),
        choice<Global<&GlobalOptions::route>, RouteKind>(
            "route", 2, "cross each free link at its midpoint, or where the route is shortest",
            "`\"midpoint\"` (the paper) or `\"optimised\"` (shortest crossings of the same free links; also "
            "`\"optimized\"`)",
            {{"optimized", "optimised"}}),
        boolean<Top<&P::direct>>(
            "direct", "try one or two straight joint motions to a goal posture first (and along the chain)",
            "before the global stage and along the chain, try one straight joint-space motion, or two through one "
            "intermediate posture, from the current posture to a posture on the goal; a certified one ends the plan; "
            "false = the paper's chain along the whole route (our extension, see below)"),
        boolean<Top<&P::walk>>(
            "walk", "hga with direct: walk the tip's route without a GA before the body-guided chain (faster, longer paths)",
            "hga with `direct`, after the first direct try: walk the end effector's route without a GA, from IG to IG "
            "by one certified motion to a posture fitted along the route or the nearest valid one on the IG, with a "
            "direct connection every few IGs; where it gives up, the body-guided chain plans from the start. Faster in "
            "gaps and light clutter, but longer refined paths on clutter, so off by default (our extension, see "
            "below)"),
        boolean<Top<&P::refine>>(
            "refine", "shorten the planned path (certified shortcuts, tightened corners, a nearer goal posture)",
            "after planning, shorten the path: shortcuts over all joints and over blocks of joints, corners tightened, "
            "and for a point goal a goal posture nearer the path; every new motion certified, the total joint change "
            "never larger; false = the path as planned (our extension, see below)"),
        real<Top<&P::refine_time>>(
            "refine_time", 0.0, true, inf, "seconds the refinement may take at most",
            "seconds the refinement may take at most; it mostly ends sooner, by its deterministic work budget, and "
            "`time_limit` bounds it too"),
        optional_real<Top<&P::time_limit>>(
            "time_limit", 0.0, true, "none", "SECONDS",
            "stop the plan (as a failure, partial result kept) after this long",
            "seconds for a whole plan; then a \"time limit\" failure with the partial result"),
    };
}

std::string show(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

std::string shown(const OptionValue& v) {
    if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
    if (const auto* w = std::get_if<std::uint64_t>(&v)) return std::to_string(*w);
    if (const auto* d = std::get_if<double>(&v)) return show(*d);
    if (const auto* s = std::get_if<std::string>(&v)) return "\"" + *s + "\"";
    return "unset";
}

void validate_stage(const PlannerOptions& o, std::optional<OptionStage> stage) {
    for (const OptionRecord& r : option_table()) {
        if (stage && r.stage != *stage) continue;
        const std::string problem = r.check(r.get(o));
        if (!problem.empty()) throw ScenarioError(std::string("planner.") + r.name + ": " + problem);
    }
}

}  // namespace

std::string OptionRecord::flag() const {
    std::string f = std::string("--") + name;
    for (char& c : f)
        if (c == '_') c = '-';
    return f;
}

const std::string* OptionRecord::find_choice(const std::string& text) const {
    for (const std::string& c : choices)
        if (c == text) return &c;
    for (const auto& [alias, meant] : aliases)
        if (alias == text) return find_choice(meant);
    return nullptr;
}

std::string OptionRecord::choices_text() const {
    std::string out;
    for (std::size_t i = 0; i < choices.size(); ++i)
        out += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + ("\"" + choices[i] + "\"");
    return out;
}

std::string OptionRecord::default_text() const {
    const OptionValue v = get(PlannerOptions{});
    if (std::holds_alternative<std::monostate>(v)) return unset_meaning ? unset_meaning : "unset";
    if (const auto* d = std::get_if<double>(&v)) {
        std::ostringstream s;
        s << *d;
        return s.str();
    }
    return shown(v);
}

std::string OptionRecord::range_text() const {
    std::ostringstream s;
    switch (type) {
        case OptionType::boolean: return "true, false";
        case OptionType::choice: {
            std::string out;
            for (const std::string& c : choices) out += (out.empty() ? "" : ", ") + ("`\"" + c + "\"`");
            return out;
        }
        case OptionType::whole:
            if (whole_upper == std::numeric_limits<std::uint64_t>::max()) return ">= " + std::to_string(whole_lower);
            return std::to_string(whole_lower) + " .. " + std::to_string(whole_upper);
        case OptionType::real:
            if (std::isinf(upper)) s << (lower_open ? "> " : ">= ") << lower;
            else s << lower << " .. " << upper;
            return s.str();
    }
    return {};
}

std::string OptionRecord::check(const OptionValue& value) const {
    switch (type) {
        case OptionType::boolean: return {};
        case OptionType::choice: {
            const std::string& s = std::get<std::string>(value);
            for (const std::string& c : choices)
                if (c == s) return {};
            return "must be " + choices_text();
        }
        case OptionType::whole: {
            const std::uint64_t v = std::get<std::uint64_t>(value);
            if (v >= whole_lower && v <= whole_upper) return {};
            std::string range = "[" + std::to_string(whole_lower) + ", " + std::to_string(whole_upper) + "]";
            if (range_note) range += std::string(" (") + range_note + ")";
            return "must be in " + range + ", got " + std::to_string(v);
        }
        case OptionType::real: {
            if (std::holds_alternative<std::monostate>(value)) return optional ? "" : "must be set";
            const double v = std::get<double>(value);
            const bool above = lower_open ? v > lower : v >= lower;
            if (std::isfinite(v) && above && v <= upper) return {};
            if (std::isinf(upper))
                return std::string("must be a finite number ") + (lower_open ? "> " : ">= ") + show(lower) + ", got " +
                       show(v);
            return "must be in [" + show(lower) + ", " + show(upper) + "], got " + show(v);
        }
    }
    return {};
}

const std::vector<OptionRecord>& option_table() {
    static const std::vector<OptionRecord> table = make_table();
    return table;
}

const OptionRecord* find_option(const std::string& name) {
    for (const OptionRecord& r : option_table())
        if (name == r.name) return &r;
    return nullptr;
}

void PlannerOptions::validate() const { validate_stage(*this, std::nullopt); }

void GeneticOptions::validate() const {
    PlannerOptions o;
    o.genetic = *this;
    validate_stage(o, OptionStage::genetic);
}

void GlobalOptions::validate() const {
    PlannerOptions o;
    o.global = *this;
    validate_stage(o, OptionStage::global);
}

std::string options_markdown() {
    std::string out = "| option | default | range | meaning |\n| --- | --- | --- | --- |\n";
    for (const OptionRecord& r : option_table()) {
        // Names and booleans as code, numbers and the meaning of unset as text.
        std::string def = r.default_text();
        if (r.type == OptionType::choice || r.type == OptionType::boolean) def = "`" + def + "`";
        out += std::string("| `") + r.name + "` | " + def + " | " + r.range_text() + " | " + r.description + " |\n";
    }
    return out;
}

const char* to_string(GaMode mode) {
    switch (mode) {
        case GaMode::hga: return "hga";
        case GaMode::conventional: return "conventional";
    }
    return "?";
}

const char* to_string(CollisionCheck check) {
    switch (check) {
        case CollisionCheck::motion: return "motion";
        case CollisionCheck::configuration: return "configuration";
    }
    return "?";
}

const char* to_string(RouteKind route) {
    switch (route) {
        case RouteKind::midpoint: return "midpoint";
        case RouteKind::optimised: return "optimised";
    }
    return "?";
}

}  // namespace hgaplan
