#pragma once
/// @file
/// Every option of the planner: PlannerOptions, which nests each stage's own struct
/// (GeneticOptions, GlobalOptions), and the option table, one record per option (after HiGHS's
/// HighsOptions.h). The table is the one place that names an option and gives its type, range,
/// default and description: validation, the scenario's "planner" block (JSON in and out), the
/// Python keyword arguments, hga_plan's flags and usage, and the README's options section are
/// all driven by it.
#include "hgaplan/genetic/options.hpp"
#include "hgaplan/global/options.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace hgaplan {

struct PlannerOptions {
    /// The genetic algorithm's options (one run per intermediate goal).
    GeneticOptions genetic;
    /// The global path planner's options (route and intermediate goals).
    GlobalOptions global;
    /// (body_guidance) hga only: plan for the whole arm, not only its tip (our extension; false =
    /// the paper's tip-only global planner). The route is one the body can follow: among the
    /// homotopy classes of the body (the start posture's body followed by the tip's route), only
    /// those whose taut backbone from the base to the tip is within reach (find_body_route); an
    /// IG no posture of its class can reach fails the plan at once. Each IG's backbone then
    /// guides the GA: a fitness term for the joints' distance from it and fitted seeds (see
    /// GoalQuery::backbone).
    bool body_guidance = true;
    /// (base_cut) hga with body_guidance only: route the tip, and lay the body's backbones, off
    /// the base joint's cut first, a slit from the base along the direction the first link can
    /// never point in (see guide_body); only when no such route exists, across it. A tip swept
    /// round the base past that direction leaves the body wound round the base, which a long
    /// arm cannot be. false = routes that ignore the base joint's range. Our extension.
    bool base_cut = true;
    /// (backtracks) Budget of backtracking steps per plan, 0 .. 100000; 0 = the paper's single
    /// pass. When an IG is not reached, the planner drops the previous IG's answer and solves
    /// that IG again from a fresh random population (another posture, say the other elbow
    /// branch), then retries; at the first IG it retries that IG from a fresh population
    /// (start-seeded with seed_from_start). A greedy chain of answers can walk into a posture
    /// from which the next IG has no valid motion; this lets it out. Our extension.
    std::size_t backtracks = 8;
    /// (goal_postures) hga only: when the chain from the start fails, up to this many valid
    /// postures on the goal are searched for (a GA on the goal alone), and from each a chain is
    /// planned back along the IGs until one certified motion joins it to the chain from the
    /// start, as RRTConnect joins its two trees (see hgaplan/planner/chain.hpp). 0 .. 1000;
    /// 0 = the paper's single chain. Our extension.
    std::size_t goal_postures = 4;
    /// (routes) hga with body_guidance only: when the chain from the start fails, it is planned
    /// again on body routes of other homotopy classes (alternative_body_guide), up to this many
    /// routes in all, before the goal postures are searched for. 1 .. 16; 1 = the one route. A
    /// failed chain mostly failed for its class (the body on the wrong side of an obstacle),
    /// which no re-solve along the same route changes. Our extension.
    std::size_t routes = 2;
    /// (direct) Before the global stage and along the chain, try one straight joint-space motion,
    /// or two, from the current posture to a posture on the goal (see hgaplan/connect/direct.hpp);
    /// when one is certified free the plan ends with it. Our extension; false = the paper's
    /// method, the chain of GA answers along the whole route.
    bool direct = true;
    /// (walk) hga with direct: before the body-guided chain, walk the tip's route without a GA, from
    /// IG to IG by a posture fitted along the route (or the nearest valid one) that one certified
    /// motion reaches, with a direct connection every few IGs (see hgaplan/connect/walk.hpp); the
    /// chain plans only where the walk gives up. Our extension, off by default: it is faster in
    /// gaps and light clutter but its refined paths are longer than the chain's on clutter.
    bool walk = false;
    /// (refine) After planning, shorten the path (see hgaplan/refine/refine.hpp): shortcuts over
    /// all joints and over blocks of joints, corners tightened, a goal posture nearer the path
    /// when the goal is a point. Every new motion is certified; the L1 joint change never grows.
    /// Our extension; false = the path as the chain planned it.
    bool refine = true;
    /// (refine_time) Seconds the refinement may run at most, > 0. It mostly ends sooner, by its
    /// work budget (deterministic); when this ends it first, the result depends on the machine.
    /// A plan's time_limit bounds it too.
    double refine_time = 0.5;
    /// (time_limit) Wall-clock limit of a whole plan, seconds, > 0; unset: none.
    std::optional<double> time_limit;

    /// Checks every option against its record in the option table.
    /// @throws ScenarioError naming the field ("planner.population") when a value is out of range.
    void validate() const;
};

/// The kind of value an option holds.
enum class OptionType {
    boolean,  ///< true or false
    whole,    ///< a whole number in [whole_lower, whole_upper]
    real,     ///< a finite number in the record's range; with `optional` it may be unset
    choice,   ///< one of `choices` (an enum's names, in the enum's order)
};

/// Which struct an option lives in.
enum class OptionStage { genetic, global, planner };

/// An option's value in the table's terms: unset (an optional real), a boolean, a whole number,
/// a real or a choice's name.
using OptionValue = std::variant<std::monostate, bool, std::uint64_t, double, std::string>;

/// One option. Its name is the JSON key in the "planner" block, the Python keyword argument and,
/// with '-' for '_', hga_plan's flag (--max-generations).
struct OptionRecord {
    const char* name;
    OptionType type;
    OptionStage stage;
    /// One line for hga_plan's usage.
    const char* summary;
    /// One paragraph for the README (markdown: `code` spans only).
    const char* description;
    /// For the usage: what the flag takes ("N", "X", "SECONDS", "true|false", "hga|conventional").
    std::string metavar;
    /// whole: the inclusive range.
    std::uint64_t whole_lower = 0;
    std::uint64_t whole_upper = 0;
    /// real: lower (excluded when lower_open) .. upper (inclusive; infinity: none).
    double lower = 0.0;
    bool lower_open = false;
    double upper = 0.0;
    /// Added to a range message in parentheses ("0 = all cores").
    const char* range_note = nullptr;
    /// real: may be unset (JSON null, Python None); unset_meaning says what unset means.
    bool optional = false;
    const char* unset_meaning = nullptr;
    /// choice: the accepted names, in the enum's order, and other spellings accepted for them.
    std::vector<std::string> choices;
    std::vector<std::pair<std::string, std::string>> aliases;
    /// The value in `options`, and setting it (the value must be of the record's type).
    std::function<OptionValue(const PlannerOptions&)> get;
    std::function<void(PlannerOptions&, const OptionValue&)> set;

    /// "--max-generations".
    std::string flag() const;
    /// The choice a name stands for (a name in `choices` or an alias), or nullptr.
    const std::string* find_choice(const std::string& name) const;
    /// `"a" or "b"` (choice: the names, quoted), for messages.
    std::string choices_text() const;
    /// The default (PlannerOptions{}) as the documentation shows it: 100, 0.05, true, "hga",
    /// or unset_meaning.
    std::string default_text() const;
    /// The accepted values as the documentation shows them: "2 .. 100000", "0 .. 1", "> 0",
    /// ">= 1", "true, false", or the choices as markdown code.
    std::string range_text() const;
    /// Empty when `value` (of the record's type) is in range, else the problem ("must be in
    /// [2, 100000], got 1"), without the field's name.
    std::string check(const OptionValue& value) const;
};

/// Every option, in the documentation's order.
const std::vector<OptionRecord>& option_table();

/// The record of `name`, or nullptr.
const OptionRecord* find_option(const std::string& name);

/// The README's options section: a markdown table of every option (name, default, meaning).
std::string options_markdown();

}  // namespace hgaplan
