#include "hgaplan/geometry/types.hpp"
#include "hgaplan/geometry/workspace.hpp"

namespace hgaplan {

double twice_signed_area(const std::vector<Vec2>& ring) {
    double sum = 0.0;
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2& p = ring[i];
        const Vec2& q = ring[(i + 1) % n];
        sum += p.x() * q.y() - q.x() * p.y();
    }
    return sum;
}

namespace {

// Orientation sign of (a, b, c) with a filtered fallback: the double determinant is trusted when it
// is clearly away from zero, otherwise recomputed in long double. Exact predicates live in the CGAL
// translation units; this is used only for the boundary test below.
int orientation_sign(const Vec2& a, const Vec2& b, const Vec2& c) {
    const long double det = (static_cast<long double>(b.x()) - a.x()) * (static_cast<long double>(c.y()) - a.y()) -
                            (static_cast<long double>(b.y()) - a.y()) * (static_cast<long double>(c.x()) - a.x());
    return (det > 0) - (det < 0);
}

bool on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
    if (orientation_sign(a, b, p) != 0) return false;
    return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
           p.y() <= std::max(a.y(), b.y());
}

}  // namespace

bool point_in_polygon(const std::vector<Vec2>& ring, const Vec2& p) {
    const std::size_t n = ring.size();
    bool inside = false;
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const Vec2& a = ring[i];
        const Vec2& b = ring[j];
        if (on_segment(a, b, p)) return true;
        // Crossing-number test with the half-open rule, so vertices are counted once.
        if ((a.y() > p.y()) != (b.y() > p.y())) {
            const int s = orientation_sign(b, a, p);
            if ((a.y() > b.y()) ? s > 0 : s < 0) inside = !inside;
        }
    }
    return inside;
}

std::string Workspace::obstacle_label(std::size_t index) const {
    std::string label = "obstacles[" + std::to_string(index) + "]";
    if (index < obstacles.size() && !obstacles[index].name.empty()) {
        // Control characters as \u00XX: a NUL would cut the message short in Python, a newline split it.
        static const char* hex = "0123456789abcdef";
        label += " (\"";
        for (const char c : obstacles[index].name) {
            const auto b = static_cast<unsigned char>(c);
            if (b < 0x20 || b == 0x7f) {
                label += "\\u00";
                label += hex[b >> 4];
                label += hex[b & 15];
            } else {
                label += c;
            }
        }
        label += "\")";
    }
    return label;
}

bool Workspace::point_in_obstacle(const Vec2& p) const {
    for (const Polygon& obstacle : obstacles) {
        if (point_in_polygon(obstacle.vertices, p)) return true;
    }
    return false;
}

}  // namespace hgaplan
