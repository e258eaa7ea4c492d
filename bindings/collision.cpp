// Motion checks and the pre-issue-11 reference checks for Python (benchmarks and tests).
#include "common.hpp"

#include "hgaplan/collision/motion.hpp"
#include "hgaplan/collision/reference.hpp"
#include "hgaplan/errors.hpp"
#include "hgaplan/kinematics/forward.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <thread>
#include <vector>

namespace py = pybind11;

namespace hgaplan::python {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void check_size(const ScenarioHandle& h, Eigen::Index n, const char* what) {
    if (static_cast<std::size_t>(n) != h.scenario.robot.dof()) {
        throw ScenarioError(std::string(what) + ": has " + std::to_string(n) + " joint angles, the robot has " +
                            std::to_string(h.scenario.robot.dof()) + " joints");
    }
}

const char* status_name(MotionStatus s) {
    switch (s) {
        case MotionStatus::free: return "free";
        case MotionStatus::contact: return "contact";
        case MotionStatus::budget: return "budget";
    }
    return "budget";
}

using MotionFn = MotionResult (*)(const CollisionChecker&, const double*, const double*, const MotionCheckOptions&,
                                  MotionScratch*, const MotionStart*);

MotionFn motion_fn(bool reference) { return reference ? &check_motion_reference : &check_motion; }

}  // namespace

void init_collision(py::module_& m) {
    m.def("check_motion", [](const ScenarioHandle& h, const Eigen::Ref<const Eigen::VectorXd>& q0,
                             const Eigen::Ref<const Eigen::VectorXd>& q1, std::size_t max_queries, bool reference,
                             bool directional) {
        check_size(h, q0.size(), "q0");
        check_size(h, q1.size(), "q1");
        const Eigen::VectorXd a = q0, b = q1;
        MotionCheckOptions options;
        options.max_queries = max_queries;
        options.directional = directional;
        const MotionResult r = motion_fn(reference)(*h.checker, a.data(), b.data(), options, nullptr, nullptr);
        py::dict out;
        out["status"] = status_name(r.status);
        out["t"] = r.t;
        out["queries"] = r.queries;
        out["kind"] = kind_name(r.contact.kind);
        out["link"] = r.contact.link;
        out["other"] = r.contact.other;
        return out;
    }, py::arg("scenario"), py::arg("q0"), py::arg("q1"), py::arg("max_queries") = 20000, py::arg("reference") = false,
       py::arg("directional") = true,
       R"pbdoc(The certified straight joint-space motion check from q0 to q1: a dict with status
("free", "contact" or "budget"), t, queries, and the contact's kind, link and other.
reference=True runs the check as it was before issue 11; directional=False the check without
its directional step (MotionCheckOptions::directional).)pbdoc");

    m.def("check_motions_batch", [](const ScenarioHandle& h, const Eigen::Ref<const Eigen::VectorXd>& q0,
                                    const Eigen::Ref<const RowMatrix>& Q1, bool reference, bool shared_start,
                                    std::size_t max_queries, std::size_t max_probes, bool directional) {
        check_size(h, q0.size(), "q0");
        check_size(h, Q1.cols(), "Q1");
        const Eigen::VectorXd a = q0;
        Eigen::Matrix<std::int8_t, Eigen::Dynamic, 1> status(Q1.rows());
        Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1> queries(Q1.rows());
        {
            py::gil_scoped_release release;
            MotionCheckOptions options;
            options.max_queries = max_queries;
            options.max_probes = max_probes;
            options.directional = directional;
            MotionScratch scratch;
            MotionStart start;
            if (shared_start && h.scenario.robot.within_limits(a.data()))
                start = prepare_motion_start(*h.checker, a.data());
            const MotionFn fn = motion_fn(reference);
            for (Eigen::Index n = 0; n < Q1.rows(); ++n) {
                const MotionResult r = fn(*h.checker, a.data(), Q1.row(n).data(), options, &scratch,
                                          shared_start ? &start : nullptr);
                status(n) = static_cast<std::int8_t>(r.status);
                queries(n) = static_cast<std::int64_t>(r.queries);
            }
        }
        return py::make_tuple(status, queries);
    }, py::arg("scenario"), py::arg("q0"), py::arg("Q1"), py::arg("reference") = false, py::arg("shared_start") = true,
       py::arg("max_queries") = 20000, py::arg("max_probes") = 2, py::arg("directional") = true,
       R"pbdoc(check_motion from q0 to each row of Q1, as the GA does it (one prepare_motion_start for
q0 when shared_start): (status, queries), status 0 free, 1 contact, 2 budget. GIL released.)pbdoc");

    m.def("collides_soa_blocks", [](const ScenarioHandle& h, py::array_t<double, py::array::c_style> blocks,
                                    unsigned threads) {
        if (blocks.ndim() != 3) throw ScenarioError("blocks: needs shape (blocks, k, B)");
        check_size(h, blocks.shape(1), "blocks");
        if (threads < 1) throw ScenarioError("threads: must be at least 1, got 0");
        const std::size_t nb = static_cast<std::size_t>(blocks.shape(0)), k = static_cast<std::size_t>(blocks.shape(1));
        const std::size_t per = static_cast<std::size_t>(blocks.shape(2));
        py::array_t<std::uint8_t> out(static_cast<py::ssize_t>(nb * per));
        const double* in = blocks.data();
        std::uint8_t* o = out.mutable_data();
        py::gil_scoped_release release;
        // Whole blocks per thread: each answer depends only on its configuration.
        std::vector<std::thread> pool;
        const std::size_t share = (nb + threads - 1) / threads;
        for (unsigned w = 0; w < threads; ++w) {
            const std::size_t b0 = std::min(nb, w * share), b1 = std::min(nb, b0 + share);
            pool.emplace_back([&, b0, b1] {
                for (std::size_t b = b0; b < b1; ++b) h.checker->collides_batch(in + b * k * per, per, o + b * per);
            });
        }
        for (std::thread& t : pool) t.join();
        return out;
    }, py::arg("scenario"), py::arg("blocks"), py::arg("threads") = 1,
       R"pbdoc(CollisionChecker::collides_batch on each block of a (blocks, k, B) array, block b holding B
configurations one row per joint (as a population stored joint-major): (blocks * B,) uint8, on
`threads` threads (whole blocks each). The benchmark's batch column.)pbdoc");

    m.def("plain_segment_tests", [](const Eigen::Ref<const RowMatrix>& S) {
        if (S.cols() != 8) throw ScenarioError("S: needs 8 columns (ax ay bx by cx cy dx dy)");
        std::int64_t hits = 0;
        py::gil_scoped_release release;
        for (Eigen::Index n = 0; n < S.rows(); ++n) {
            const double* r = S.row(n).data();
            auto orient = [](double px, double py, double qx, double qy, double sx, double sy) {
                return (qx - px) * (sy - py) - (qy - py) * (sx - px);
            };
            const double d1 = orient(r[4], r[5], r[6], r[7], r[0], r[1]);
            const double d2 = orient(r[4], r[5], r[6], r[7], r[2], r[3]);
            const double d3 = orient(r[0], r[1], r[2], r[3], r[4], r[5]);
            const double d4 = orient(r[0], r[1], r[2], r[3], r[6], r[7]);
            hits += (d1 * d2 <= 0.0 && d3 * d4 <= 0.0);
        }
        return hits;
    }, py::arg("S"), R"pbdoc(The benchmark's yardstick: a plain segment-crossing test (four orientations)
on each row (ax ay bx by cx cy dx dy) of S; returns how many cross.)pbdoc");

    m.def("collides_order_batch", [](const ScenarioHandle& h, const Eigen::Ref<const RowMatrix>& Q, bool self_first) {
        check_size(h, Q.cols(), "Q");
        Eigen::Matrix<bool, Eigen::Dynamic, 1> out(Q.rows());
        py::gil_scoped_release release;
        const Robot& robot = h.scenario.robot;
        std::vector<double> xy(2 * (robot.dof() + 1));
        for (Eigen::Index n = 0; n < Q.rows(); ++n) {
            const double* q = Q.row(n).data();
            if (!robot.within_limits(q)) {
                out(n) = true;
                continue;
            }
            forward_into(robot, q, xy.data());
            out(n) = self_first ? collides_positions_self_first(*h.checker, xy.data())
                                : h.checker->collides_positions(xy.data());
        }
        return out;
    }, py::arg("scenario"), py::arg("Q"), py::arg("self_first"),
       R"pbdoc(collides() per row of Q with the obstacles before self-collision (self_first=False, the
checker's order) or after: the early-out order benchmark. Same answers either way.)pbdoc");

    m.def("collides_batch_threads", [](const ScenarioHandle& h, const Eigen::Ref<const RowMatrix>& Q,
                                       unsigned threads) {
        check_size(h, Q.cols(), "Q");
        if (threads < 1) throw ScenarioError("threads: must be at least 1, got 0");
        Eigen::Matrix<bool, Eigen::Dynamic, 1> out(Q.rows());
        py::gil_scoped_release release;
        // Contiguous slices, one per thread: each answer depends only on its row.
        const Eigen::Index n = Q.rows(), per = (n + threads - 1) / threads;
        std::vector<std::thread> pool;
        for (unsigned w = 0; w < threads; ++w) {
            const Eigen::Index begin = std::min<Eigen::Index>(n, w * per), end = std::min<Eigen::Index>(n, begin + per);
            pool.emplace_back([&, begin, end] {
                for (Eigen::Index r = begin; r < end; ++r) out(r) = h.checker->collides(Q.row(r).data());
            });
        }
        for (std::thread& t : pool) t.join();
        return out;
    }, py::arg("scenario"), py::arg("Q"), py::arg("threads"),
       R"pbdoc(collides() per row of Q on `threads` threads (the benchmark's 1 against 2 threads).)pbdoc");

    m.def("collides_reference_batch", [](const ScenarioHandle& h, const Eigen::Ref<const RowMatrix>& Q) {
        check_size(h, Q.cols(), "Q");
        Eigen::Matrix<bool, Eigen::Dynamic, 1> out(Q.rows());
        py::gil_scoped_release release;
        for (Eigen::Index n = 0; n < Q.rows(); ++n) out(n) = collides_reference(*h.checker, Q.row(n).data());
        return out;
    }, py::arg("scenario"), py::arg("Q"),
       R"pbdoc(The configuration check as it was before issue 11, per row of Q: the benchmark's "old".)pbdoc");
}

}  // namespace hgaplan::python
