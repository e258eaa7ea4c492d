// Placeholder until the global bindings land (owned by the engineer of that issue).
#include "common.hpp"

namespace hgaplan::python {
void init_global(pybind11::module_&) {}
}  // namespace hgaplan::python
