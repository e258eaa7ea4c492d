// Placeholder until the decompose subcommand lands (owned by the engineer of that issue).
#include "commands.hpp"

namespace hgaplan::app {
int run_decompose(const std::vector<std::string>&) { return report_error("'decompose' is not built yet"); }
}  // namespace hgaplan::app
