#include "hgaplan/robot/robot.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace hgaplan {

double Robot::reach() const { return std::accumulate(links.begin(), links.end(), 0.0); }

double Robot::shortest_link() const {
    return links.empty() ? 0.0 : *std::min_element(links.begin(), links.end());
}

double Robot::mean_link() const { return links.empty() ? 0.0 : reach() / static_cast<double>(links.size()); }

bool Robot::within_limits(const double* q) const {
    for (std::size_t i = 0; i < links.size(); ++i) {
        if (!(q[i] >= limits[i].lo && q[i] <= limits[i].hi)) return false;  // also rejects NaN
    }
    return true;
}

}  // namespace hgaplan
