// CGAL translation unit for polygon predicates and convex partition. Kept separate because each
// CGAL unit costs ~10 s and ~1 GB to compile.
#include "hgaplan/geometry/polygon_ops.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/partition_2.h>

#include <algorithm>
#include <iterator>
#include <list>

namespace hgaplan {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;
using Segment = Kernel::Segment_2;

Point to_cgal(const Vec2& p) { return {p.x(), p.y()}; }

bool boxes_overlap(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    return std::max(std::min(a.x(), b.x()), std::min(c.x(), d.x())) <=
               std::min(std::max(a.x(), b.x()), std::max(c.x(), d.x())) &&
           std::max(std::min(a.y(), b.y()), std::min(c.y(), d.y())) <=
               std::min(std::max(a.y(), b.y()), std::max(c.y(), d.y()));
}

}  // namespace

std::vector<Vec2> clean_ring(const std::vector<Vec2>& ring) {
    std::vector<Vec2> out;
    out.reserve(ring.size());
    for (const Vec2& p : ring) {
        if (out.empty() || out.back() != p) out.push_back(p);
    }
    while (out.size() > 1 && out.front() == out.back()) out.pop_back();
    // Drop collinear vertices until none is left; a fold-back (spike) is collinear too and is
    // removed here only when it does not reverse direction, so find_edge_crossing still sees it.
    bool changed = true;
    while (changed && out.size() >= 3) {
        changed = false;
        for (std::size_t i = 0; i < out.size() && out.size() >= 3; ++i) {
            const Vec2& prev = out[(i + out.size() - 1) % out.size()];
            const Vec2& cur = out[i];
            const Vec2& next = out[(i + 1) % out.size()];
            if (CGAL::collinear(to_cgal(prev), to_cgal(cur), to_cgal(next)) &&
                CGAL::collinear_are_strictly_ordered_along_line(to_cgal(prev), to_cgal(cur), to_cgal(next))) {
                out.erase(out.begin() + static_cast<std::ptrdiff_t>(i));
                changed = true;
                --i;
            }
        }
    }
    return out;
}

std::optional<std::pair<std::size_t, std::size_t>> find_edge_crossing(const std::vector<Vec2>& ring) {
    const std::size_t n = ring.size();
    if (n < 3) return std::nullopt;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2& a = ring[i];
        const Vec2& b = ring[(i + 1) % n];
        for (std::size_t j = i + 1; j < n; ++j) {
            const Vec2& c = ring[j];
            const Vec2& d = ring[(j + 1) % n];
            const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
            if (!boxes_overlap(a, b, c, d)) continue;
            if (adjacent) {
                // Adjacent edges share a vertex; they cross only when one folds back along the other.
                const Vec2& shared = (j == i + 1) ? b : a;
                const Vec2& p = (j == i + 1) ? a : b;
                const Vec2& q = (j == i + 1) ? d : c;
                if (CGAL::collinear(to_cgal(p), to_cgal(shared), to_cgal(q)) &&
                    !CGAL::collinear_are_ordered_along_line(to_cgal(p), to_cgal(shared), to_cgal(q))) {
                    return std::make_pair(i, j);
                }
                continue;
            }
            if (CGAL::do_intersect(Segment(to_cgal(a), to_cgal(b)), Segment(to_cgal(c), to_cgal(d)))) {
                return std::make_pair(i, j);
            }
        }
    }
    return std::nullopt;
}

std::vector<std::vector<Vec2>> convex_partition(const std::vector<Vec2>& input, std::size_t max_vertices) {
    max_vertices = std::max<std::size_t>(max_vertices, 3);
    std::vector<Vec2> ring = clean_ring(input);
    if (twice_signed_area(ring) < 0) std::reverse(ring.begin(), ring.end());

    std::vector<std::vector<Vec2>> convex;
    bool is_convex = true;
    for (std::size_t i = 0; i < ring.size() && is_convex; ++i) {
        const Vec2& a = ring[i];
        const Vec2& b = ring[(i + 1) % ring.size()];
        const Vec2& c = ring[(i + 2) % ring.size()];
        is_convex = CGAL::orientation(to_cgal(a), to_cgal(b), to_cgal(c)) != CGAL::RIGHT_TURN;
    }
    if (is_convex) {
        convex.push_back(ring);
    } else {
        using Traits = CGAL::Partition_traits_2<Kernel>;
        using PartitionPolygon = Traits::Polygon_2;
        PartitionPolygon polygon;
        for (const Vec2& p : ring) polygon.push_back(to_cgal(p));
        std::list<PartitionPolygon> parts;
        CGAL::approx_convex_partition_2(polygon.vertices_begin(), polygon.vertices_end(), std::back_inserter(parts),
                                        Traits());
        for (const PartitionPolygon& part : parts) {
            std::vector<Vec2> piece;
            for (auto v = part.vertices_begin(); v != part.vertices_end(); ++v) piece.emplace_back(v->x(), v->y());
            piece = clean_ring(piece);
            if (piece.size() >= 3) convex.push_back(std::move(piece));
        }
    }

    // Box2D-sized pieces: fan a big convex piece into chunks that share its first vertex.
    std::vector<std::vector<Vec2>> pieces;
    for (const std::vector<Vec2>& piece : convex) {
        if (piece.size() <= max_vertices) {
            pieces.push_back(piece);
            continue;
        }
        std::size_t start = 1;
        while (start + 1 < piece.size()) {
            std::vector<Vec2> chunk{piece[0]};
            const std::size_t end = std::min(piece.size() - 1, start + max_vertices - 2);
            for (std::size_t i = start; i <= end; ++i) chunk.push_back(piece[i]);
            pieces.push_back(std::move(chunk));
            start = end;
        }
    }
    return pieces;
}

}  // namespace hgaplan
