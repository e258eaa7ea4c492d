#pragma once
/// @file
/// A planning problem: workspace, robot, start configuration, goal point and planner options.
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/geometry/workspace.hpp"
#include "hgaplan/options/options.hpp"
#include "hgaplan/robot/robot.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hgaplan {

class DecompositionCache;

/// Size limits, so that absurd input gets a message rather than exhausting memory.
struct ScenarioLimits {
    static constexpr std::size_t max_links = 2000;
    static constexpr std::size_t max_obstacles = 10000;
    static constexpr std::size_t max_vertices_per_obstacle = 4096;
    static constexpr std::size_t max_total_vertices = 100000;
    /// Coordinates and lengths beyond this magnitude are rejected (they lose all precision).
    static constexpr double max_magnitude = 1e9;
    /// Input documents larger than this many bytes are rejected.
    static constexpr std::size_t max_document_bytes = 64u << 20;
};

struct Scenario {
    std::string name;
    Workspace workspace;
    Robot robot;
    /// Start configuration: k relative joint angles, radians.
    std::vector<double> start;
    /// Goal: a point for the end effector.
    Vec2 goal = Vec2::Zero();
    /// Optionally the posture to end in (k angles, radians; "goal_configuration"), as OMPL and most
    /// arm users state goals: its end effector must be on the goal (within goal_tolerance), and
    /// the plan's last row is then exactly this posture. Our extension (the paper's goal is the
    /// point).
    std::optional<std::vector<double>> goal_configuration;
    PlannerOptions options;
};

/// Checks a scenario built in code (parse_scenario already calls it): geometry, sizes, limits,
/// that the start is valid and the goal reachable.
/// @throws ScenarioError naming the field and the problem.
void validate_scenario(const Scenario& scenario);

/// A prepared problem: a scenario validated once, with its collision checker (the convex
/// partition of its obstacles) built once and shared by whatever plans or checks it: the
/// Planner, the Python Scenario object, the bindings' checks; and the decompositions of its
/// workspace, made when a plan first needs them and shared by every later plan of it (of any
/// goal: see with_goal and Planner::plan_many). Copies share both.
class Problem {
public:
    /// Validates `scenario` (as validate_scenario) and keeps the checker that validation built.
    /// @throws ScenarioError naming the field and the problem.
    explicit Problem(Scenario scenario);

    const Scenario& scenario() const { return scenario_; }
    const CollisionChecker& checker() const { return *checker_; }
    const std::shared_ptr<const CollisionChecker>& shared_checker() const { return checker_; }
    /// The decompositions of its workspace (see hgaplan/global/decomposition_cache.hpp).
    DecompositionCache& decompositions() const { return *decompositions_; }

    /// The same problem with other planner options (validated), sharing the checker: the
    /// geometry does not depend on them.
    /// @throws ScenarioError naming the option.
    Problem with_options(const PlannerOptions& options) const;

    /// The same problem with another goal (and goal_configuration, or none), validated as the
    /// scenario's goal is (in the bounds, in free space, within reach; the posture valid and on
    /// it), sharing the checker and the decompositions: they do not depend on the goal.
    /// @throws ScenarioError naming the field ("goal", "goal_configuration[2]").
    Problem with_goal(const Vec2& goal, std::optional<std::vector<double>> goal_configuration = std::nullopt) const;

private:
    Scenario scenario_;
    std::shared_ptr<const CollisionChecker> checker_;
    std::shared_ptr<DecompositionCache> decompositions_;
};

/// Parses scenario format v1 (JSON) and validates it. Unknown keys are errors.
/// @throws ScenarioError ("line 3, column 7: ..." for malformed JSON).
Scenario parse_scenario(const std::string& json_text);

/// Reads and parses a scenario file.
/// @throws ScenarioError when the file cannot be read or is invalid.
Scenario load_scenario(const std::string& path);

/// parse_scenario and load_scenario as a prepared problem: validated once, the checker that
/// validation built kept.
/// @throws ScenarioError as they do.
Problem parse_problem(const std::string& json_text);
Problem load_problem(const std::string& path);

/// Applies a JSON object of planner options ({"population": 50, ...}) on top of `options`,
/// naming fields as "<context>.<key>". Unknown keys are errors.
/// @throws ScenarioError.
void apply_planner_options(PlannerOptions& options, const std::string& json_object_text,
                           const std::string& context = "planner");

/// The options as a JSON object text, every field present (unset optionals as null).
std::string planner_options_to_json(const PlannerOptions& options);

/// The scenario as format v1 JSON text.
std::string scenario_to_json(const Scenario& scenario);

}  // namespace hgaplan
