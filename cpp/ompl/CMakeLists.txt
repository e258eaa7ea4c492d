# hga_ompl: the OMPL peer of the benchmarks (optional; added by the top-level CMakeLists.txt only
# when find_package(ompl CONFIG) succeeds). It links the same core, so OMPL's planners call
# hgaplan's own CollisionChecker and check_motion.
add_executable(hga_ompl hga_ompl.cpp)
set_target_properties(hga_ompl PROPERTIES CXX_EXTENSIONS OFF)
if(TARGET ompl::ompl)
  # OMPL >= 1.6 exports a target.
  target_link_libraries(hga_ompl PRIVATE ompl::ompl)
else()
  # OMPL 1.5 (Debian 12) only sets variables; its headers are treated as system headers so that
  # their warnings do not drown ours.
  # Debian 12's omplConfig.cmake also lists Boost libraries by absolute path, some of which only
  # the -dev packages provide (libboost_filesystem.so); libompl.so already records them as
  # dependencies, so missing ones are dropped rather than required.
  set(HGAPLAN_OMPL_LIBRARIES "")
  foreach(lib IN LISTS OMPL_LIBRARIES)
    if(NOT IS_ABSOLUTE "${lib}" OR EXISTS "${lib}")
      list(APPEND HGAPLAN_OMPL_LIBRARIES "${lib}")
    endif()
  endforeach()
  target_include_directories(hga_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(hga_ompl PRIVATE ${HGAPLAN_OMPL_LIBRARIES})
endif()
target_link_libraries(hga_ompl PRIVATE hgaplan::core CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
hgaplan_set_warnings(hga_ompl)

hgaplan_install_program(hga_ompl)
