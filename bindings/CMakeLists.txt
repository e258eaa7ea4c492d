# The Python module hgaplan._core: thin pybind11 wrappers over the core library.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.12 CONFIG REQUIRED)

file(GLOB HGAPLAN_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
python_add_library(_core MODULE ${HGAPLAN_BINDING_SOURCES} WITH_SOABI)
target_link_libraries(_core PRIVATE hgaplan::core pybind11::headers)
target_compile_definitions(_core PRIVATE HGAPLAN_VERSION="${PROJECT_VERSION}")
set_target_properties(_core PROPERTIES CXX_EXTENSIONS OFF CXX_VISIBILITY_PRESET hidden)
hgaplan_set_warnings(_core)
# Every binding source parses pybind11 and its Eigen caster and instantiates much the same pybind11
# templates: a unity build compiles those once per batch. Two batches of similar cost, one for each
# core of a 2-core machine.
hgaplan_unity_groups(_core
  bindings_a global.cpp scenario.cpp refine.cpp
  bindings_b planner.cpp collision.cpp module.cpp)
install(TARGETS _core DESTINATION hgaplan)
