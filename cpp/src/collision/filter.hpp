#pragma once
/// @file
/// The configuration check's fast path (issue 11), private to the collision area.
///
/// forward_into's positions come from libm's sin and cos, one call per link, which cost more
/// than the whole collision test on long arms. The filter computes the positions with
/// fast_sincos instead (vectorised, within trig_error of libm) and bounds how far each
/// coordinate can be from forward_into's: E, from the link lengths and the rounding of the sums.
/// It then asks every question of the configuration check with that margin, and with the
/// rounding of the check's own arithmetic: a test whose answer on forward_into's positions is
/// decided whatever the positions within E, and whatever the rounding, gets that answer; any
/// other test makes the whole verdict "unsure", and the caller runs the exact check. So the
/// answers are the exact check's, bit for bit; only near-touching configurations (within about
/// 1e-12 of the scene size) pay for the exact check too.
///
/// The broadphase groups the links in chunks of 8 with their box: chunks far from every piece
/// and from each other are done with one box test, and a chunk whose links all advance in x (or
/// all in y, or all recede) cannot cross itself, nor its neighbour advancing the same way: the
/// boxes of two links with a link between them are then apart, and the exact check never gets
/// past its box test on them.
///
/// Segment arms only (bars keep the exact path: their outlines need a division per link).
#include "hgaplan/geometry/workspace.hpp"
#include "hgaplan/robot/robot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace hgaplan::detail {

enum class Verdict { free, hit, unsure };
enum class FrameStatus { ok, outside_limits, out_of_range };

/// The configuration check's uniform grid over the pieces' boxes (see checker.cpp): cells found
/// by one monotone formula, cell -> pieces in CSR form.
/// The cell of coordinate x on a grid from x0 with cells 1 / inv wide, n of them: floor((x - x0) *
/// inv) clamped to [0, n - 1] (NaN to 0), without std::floor (a libm call on baseline x86-64, the
/// larger part of the filter's grid lookups, issue 22): below 0 it is 0, and from 0 on the
/// truncation is the floor. Monotone in x, which is all the grid needs.
inline int grid_cell(double x, double x0, double inv, int n) {
    const double v = (x - x0) * inv;
    if (!(v >= 0.0)) return 0;
    return v < static_cast<double>(n) ? static_cast<int>(v) : n - 1;
}

struct PieceGrid {
    double x0 = 0.0, y0 = 0.0, inv = 1.0;
    int nx = 1, ny = 1;
    std::vector<int> start, items;
    int cell_x(double x) const { return grid_cell(x, x0, inv, nx); }
    int cell_y(double y) const { return grid_cell(y, y0, inv, ny); }
};

/// Thread safety: const members may be called from many threads at once.
class PositionFilter {
public:
    /// Links per chunk (see above).
    static constexpr std::size_t chunk = 8;
    /// Lanes of the batch forward kinematics.
    static constexpr std::size_t lanes = 4;

    PositionFilter() = default;
    /// `rings`: the convex pieces, counter-clockwise, as the checker has them; `grid` is used
    /// when there are more than `scan_threshold` pieces.
    PositionFilter(const Robot& robot, const Bounds& bounds, const std::vector<std::vector<Vec2>>& rings,
                   const PieceGrid& grid, std::size_t scan_threshold);

    /// False for bars, empty arms and scenes whose coordinates are not finite: use the exact path.
    bool enabled() const { return enabled_; }
    /// Bound on |x - forward_into's x| per coordinate, and the margin the box tests use.
    double position_error() const { return error_; }

    /// Doubles in a frame: the approximate joint positions (k+1 x's, then k+1 y's: not
    /// forward_into's layout), then per chunk of 8 links its box and monotone bits (5 doubles).
    std::size_t frame_size() const { return 2 * (k_ + 1) + 5 * ((k_ + chunk - 1) / chunk); }
    /// The frame of q, unless q leaves its joint limits (Robot::within_limits) or a heading is
    /// beyond fast_sincos's range (then use the exact path).
    FrameStatus positions(const double* q, double* frame) const;
    /// The same for `lanes` configurations at once, column `first` onward of q_soa (joint i of
    /// configuration n at q_soa[i * count + n]); lane l's frame goes to frames + l * frame_size().
    void positions_lanes(const double* q_soa, std::size_t count, std::size_t first, double* frames,
                         FrameStatus* status) const;

    /// The configuration check's answer on forward_into's positions, from approximate ones.
    Verdict classify(const double* frame) const;

private:
    struct FPiece {
        int count;
        std::array<double, 8> vx, vy, nx, ny, out, in;  // vertices, normals, normal-test thresholds
        double xmin, ymin, xmax, ymax;
    };
    struct Chunk {
        double xmin, ymin, xmax, ymax;
        unsigned monotone;  // bits: every link advances in +x, -x, +y, -y (certainly)
    };

    void running_sums(const double* c, const double* s, std::size_t step, double* frame) const;
    Verdict segment_piece(double ax, double ay, double bx, double by, const FPiece& p) const;
    Verdict segments(const double* a, const double* b) const;

    bool enabled_ = false;
    bool self_ = true;
    std::size_t k_ = 0;
    std::size_t scan_threshold_ = 8;
    double base_x_ = 0.0, base_y_ = 0.0;
    std::vector<double> links_;
    std::vector<double> limits_;  // lo, hi per joint
    double error_ = 0.0;   // E
    double slack_ = 0.0;   // E plus the rounding of one box comparison
    double axis_c0_piece_ = 0.0, axis_c0_pair_ = 0.0, axis_c1_ = 0.0;  // axis margins: c0 + c1 |d|_1
    double wall_out_[4] = {}, wall_in_[4] = {};  // xmin ymin xmax ymax, pushed out / in by slack
    std::vector<FPiece> pieces_;
    PieceGrid grid_;
};

}  // namespace hgaplan::detail
