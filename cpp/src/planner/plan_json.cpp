// Plan -> JSON. nlohmann_json is a private dependency of the core, so it stays in this file.
#include "hgaplan/planner/plan.hpp"
#include "hgaplan/planner/trajectory.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace hgaplan {

namespace {

// ordered_json: the keys come out in the documented order, not sorted.
using json = nlohmann::ordered_json;

// JSON has no infinity or NaN: write them as null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json point(const Vec2& p) { return json::array({number(p.x()), number(p.y())}); }

json points(const std::vector<Vec2>& ps) {
    json a = json::array();
    for (const Vec2& p : ps) a.push_back(point(p));
    return a;
}

json numbers(const std::vector<double>& vs) {
    json a = json::array();
    for (double v : vs) a.push_back(number(v));
    return a;
}

json rows(const ConfigurationBatch& batch) {
    json out = json::array();
    for (Eigen::Index r = 0; r < batch.rows(); ++r) {
        json row = json::array();
        for (Eigen::Index c = 0; c < batch.cols(); ++c) row.push_back(number(batch(r, c)));
        out.push_back(std::move(row));
    }
    return out;
}

json quality(const PathQuality& q) {
    return {{"total_joint_change", number(q.total_joint_change)},
            {"joint_path_length", number(q.joint_path_length)},
            {"end_effector_path_length", number(q.end_effector_path_length)},
            {"max_joint_change", number(q.max_joint_change)},
            {"average_variation", number(q.average_variation)},
            {"waypoints", q.waypoints}};
}

// The fields measure_trajectory fills, in the plan document's order.
json trajectory_metrics(const PlanMetrics& m) {
    return {{"link_variation", numbers(m.link_variation)},
            {"average_variation", number(m.average_variation)},
            {"joint_variation", numbers(m.joint_variation)},
            {"total_joint_change", number(m.total_joint_change)},
            {"joint_path_length", number(m.joint_path_length)},
            {"max_joint_change", number(m.max_joint_change)},
            {"end_effector_path_length", number(m.end_effector_path_length)},
            {"min_clearance", number(m.min_clearance)},
            {"invalid_configurations", m.invalid_configurations},
            {"invalid_motions", m.invalid_motions}};
}

}  // namespace

std::string trajectory_metrics_json(const PlanMetrics& metrics) { return trajectory_metrics(metrics).dump(); }

const char* status_name(PlanStatus status) {
    switch (status) {
        case PlanStatus::success: return "success";
        case PlanStatus::invalid_start: return "invalid_start";
        case PlanStatus::no_route: return "no_route";
        case PlanStatus::unreachable: return "unreachable";
        case PlanStatus::no_valid_configuration: return "no_valid_configuration";
        case PlanStatus::goals_not_reached: return "goals_not_reached";
        case PlanStatus::no_goal_posture: return "no_goal_posture";
        case PlanStatus::time_limit: return "time_limit";
        case PlanStatus::invalid_on_recheck: return "invalid_on_recheck";
    }
    return "unknown";
}

std::string Plan::to_json(int indent) const {
    json doc = json::object();
    doc["success"] = success;
    doc["status"] = status_name(status);
    doc["reason"] = reason;
    doc["method"] = method;
    doc["configurations"] = rows(configurations);
    doc["chain_configurations"] = rows(chain_configurations);
    doc["connection_rows"] = connection_rows;
    doc["intermediate_goals"] = points(intermediate_goals);
    doc["route"] = points(route);
    json links = json::array();
    for (const FreeLink& l : free_links) links.push_back(json::array({point(l.a), point(l.b)}));
    doc["free_links"] = std::move(links);
    json goals = json::array();
    for (const GoalStats& g : per_goal) {
        goals.push_back({{"generations", g.generations},
                         {"evaluations", g.evaluations},
                         {"best_fitness", number(g.best_fitness)},
                         {"reached", g.reached},
                         {"distance", number(g.distance)},
                         {"valid", g.valid},
                         {"seconds", number(g.seconds)}});
    }
    doc["per_goal"] = std::move(goals);
    const PlanMetrics& m = metrics;
    json metrics_doc = trajectory_metrics(m);
    metrics_doc["goals_reached"] = m.goals_reached;
    metrics_doc["total_generations"] = m.total_generations;
    metrics_doc["total_evaluations"] = m.total_evaluations;
    metrics_doc["backtracks"] = m.backtracks;
    metrics_doc["evaluations_per_second"] = number(m.evaluations_per_second);
    metrics_doc["before_refinement"] = quality(m.before_refinement);
    doc["metrics"] = std::move(metrics_doc);
    const RefinementReport& rr = refinement;
    doc["refinement"] = {{"ran", rr.ran},           {"attempts", rr.attempts}, {"accepted", rr.accepted},
                         {"motion_checks", rr.motion_checks}, {"queries", rr.queries}, {"rounds", rr.rounds},
                         {"timed_out", rr.timed_out}};
    doc["timings"] = {{"direct_seconds", number(timings.direct_seconds)},
                      {"global_seconds", number(timings.global_seconds)},
                      {"local_seconds", number(timings.local_seconds)},
                      {"refine_seconds", number(timings.refine_seconds)},
                      {"verify_seconds", number(timings.verify_seconds)},
                      {"total_seconds", number(timings.total_seconds)}};
    doc["options"] = json::parse(planner_options_to_json(options));
    return doc.dump(indent < 0 ? -1 : indent, ' ', false, json::error_handler_t::replace);
}

}  // namespace hgaplan
