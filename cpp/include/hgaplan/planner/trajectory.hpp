#pragma once
/// @file
/// The independent re-check and quality metrics of a trajectory: one definition, used by the
/// planner for its plans, by hga_ompl for OMPL's paths and (bound as measure_trajectory) by the
/// Python benchmarks, so every planner is measured by the same code.
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/connect/motion_workers.hpp"
#include "hgaplan/planner/plan.hpp"

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace hgaplan {

/// Re-checks `configs` (rows of k joint angles) and fills the trajectory fields of `metrics`:
/// link_variation, average_variation, joint_variation, total_joint_change, joint_path_length,
/// max_joint_change, end_effector_path_length (see PathQuality), min_clearance,
/// invalid_configurations and invalid_motions (motions
/// by check_motion with the full MotionCheckOptions budget). The other fields are left as they
/// are. Motions not yet checked at `deadline` count as invalid; returns how many those are.
///
/// A trajectory of fewer than 4 motions has each motion checked as 4 equal pieces, each certified
/// on its own (a motion whose pieces are all certified is certified; where a piece runs out of
/// queries without a contact, the motion is checked whole as well, and is valid if that certifies
/// it); longer ones have their motions checked whole. The configurations and the pieces are
/// spread over the threads of `workers` (none: the calling thread alone); the split depends on the
/// trajectory only, so the figures are the same for any thread count.
/// Thread safety: as CollisionChecker (const); `workers` as MotionWorkers.
std::size_t measure_trajectory(const CollisionChecker& checker, const std::vector<std::vector<double>>& configs,
                               PlanMetrics& metrics,
                               std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max(),
                               MotionWorkers* workers = nullptr);

/// The fields measure_trajectory fills, as a JSON object text with the names and order of the
/// plan document's "metrics" (non-finite numbers as null): one definition for Plan::to_json and
/// hga_ompl's result, so that both are read by the same code.
std::string trajectory_metrics_json(const PlanMetrics& metrics);

}  // namespace hgaplan
