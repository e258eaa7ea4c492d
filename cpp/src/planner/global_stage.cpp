#include "hgaplan/planner/global_stage.hpp"

#include "hgaplan/kinematics/forward.hpp"

#include <vector>

namespace hgaplan {

double resolved_ig_spacing(const PlannerOptions& options, const Robot& robot) {
    return options.global.ig_spacing.value_or(0.5 * robot.mean_link());
}

std::vector<Vec2> start_joints(const Scenario& scenario) {
    const std::size_t k = scenario.robot.dof();
    std::vector<double> xy(2 * (k + 1));
    forward_into(scenario.robot, scenario.start.data(), xy.data());
    std::vector<Vec2> joints;
    for (std::size_t j = 0; j <= k; ++j) joints.emplace_back(xy[2 * j], xy[2 * j + 1]);
    return joints;
}

std::optional<GlobalStage> plan_alternative_stage(const Scenario& scenario, const PlannerOptions& options,
                                                  const GlobalStage& first, const std::vector<BodyGuide>& tried,
                                                  DecompositionCache* cache) {
    if (!options.body_guidance || options.genetic.mode != GaMode::hga || !first.path.found()) return std::nullopt;
    GlobalStage stage;
    stage.path = first.path;
    std::optional<BodyGuide> guide =
        alternative_body_guide(stage.path, scenario.workspace, scenario.robot, start_joints(scenario),
                               options.global.route, resolved_ig_spacing(options, scenario.robot), tried, options.base_cut,
                               cache);
    if (!guide) return std::nullopt;
    stage.guide = std::move(*guide);
    return stage;
}

GlobalStage plan_tip_stage(const Scenario& scenario, const PlannerOptions& options, DecompositionCache* cache) {
    const Robot& robot = scenario.robot;
    const std::size_t k = robot.dof();
    std::vector<double> xy(2 * (k + 1));
    forward_into(robot, scenario.start.data(), xy.data());
    const Vec2 start_point(xy[2 * k], xy[2 * k + 1]);
    GlobalStage stage;
    stage.path = plan_global_path(scenario.workspace, start_point, scenario.goal, options.global.route,
                                  resolved_ig_spacing(options, robot), cache);
    return stage;
}

void add_body_guide(GlobalStage& stage, const Scenario& scenario, const PlannerOptions& options,
                    DecompositionCache* cache) {
    if (!options.body_guidance || options.genetic.mode != GaMode::hga) return;
    stage.guide = guide_body(stage.path, scenario.workspace, scenario.robot, start_joints(scenario), options.global.route,
                             resolved_ig_spacing(options, scenario.robot), options.base_cut, cache);
}

GlobalStage plan_global_stage(const Scenario& scenario, const PlannerOptions& options, DecompositionCache* cache) {
    GlobalStage stage = plan_tip_stage(scenario, options, cache);
    add_body_guide(stage, scenario, options, cache);
    return stage;
}

}  // namespace hgaplan
