#pragma once
/// @file
/// The global stage of a plan, from a scenario and options: the one entry point the planner,
/// `hga_plan decompose` and the Python bindings share.
#include "hgaplan/global/backbone.hpp"
#include "hgaplan/global/decomposition_cache.hpp"
#include "hgaplan/global/global_planner.hpp"
#include "hgaplan/options/options.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <optional>
#include <vector>

namespace hgaplan {

/// What the global stage hands the local one.
struct GlobalStage {
    /// Decomposition, route and IGs (the body-aware route when `guide.body_route`).
    GlobalPath path;
    /// The body's guidance (empty without body guidance).
    BodyGuide guide;
};

/// Plans the global stage of `scenario` with `options` (options.global.ig_spacing unset: half
/// the mean link, as resolve_options sets it): the end effector's start point from the start
/// configuration, plan_global_path, and, with body_guidance in hga mode, guide_body from the
/// start posture's joints.
/// `cache`, when given, supplies the decompositions (made once for the scenario's workspace): the
/// stage is the same.
GlobalStage plan_global_stage(const Scenario& scenario, const PlannerOptions& options,
                              DecompositionCache* cache = nullptr);

/// plan_global_stage in its two steps, so that the planner can try the route walk on the tip's
/// route before it pays for the body's guidance: the tip's global path alone (guide empty)...
GlobalStage plan_tip_stage(const Scenario& scenario, const PlannerOptions& options, DecompositionCache* cache = nullptr);
/// ...then, with body_guidance in hga mode, guide_body on it (which may replace its route and IGs
/// by the body-aware ones).
void add_body_guide(GlobalStage& stage, const Scenario& scenario, const PlannerOptions& options,
                    DecompositionCache* cache = nullptr);

/// A global stage on another body route than those of `tried` (see alternative_body_guide; our
/// extension, PlannerOptions::routes), on `first`'s decomposition; std::nullopt when there is
/// none (also without body guidance).
std::optional<GlobalStage> plan_alternative_stage(const Scenario& scenario, const PlannerOptions& options,
                                                  const GlobalStage& first, const std::vector<BodyGuide>& tried,
                                                  DecompositionCache* cache = nullptr);

/// The start posture's joint positions, base first.
std::vector<Vec2> start_joints(const Scenario& scenario);

/// The IG spacing a plan of `robot` with `options` uses: options.global.ig_spacing, or half the
/// mean link length.
double resolved_ig_spacing(const PlannerOptions& options, const Robot& robot);

}  // namespace hgaplan
