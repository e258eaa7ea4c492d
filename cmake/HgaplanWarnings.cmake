# hgaplan_set_warnings(<target>): the project's warning set, PRIVATE so consumers are not affected.
function(hgaplan_set_warnings target)
  if(MSVC)
    target_compile_options(${target} PRIVATE /W4)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor)
  endif()
  if(HGAPLAN_WERROR)
    target_compile_options(${target} PRIVATE $<IF:$<CXX_COMPILER_ID:MSVC>,/WX,-Werror>)
  endif()
endfunction()

# hgaplan_sanitize(<target>): ASan + UBSan when HGAPLAN_SANITIZE is on. PUBLIC so that every
# executable linking the core gets the sanitizer runtime too. Every report aborts (no recovery),
# so a report fails its ctest test.
# - float-cast-overflow is not in GCC's "undefined" group: it catches out-of-range double ->
#   integer casts (how a seed of 2^64 once became 0).
# - vptr is off: CGAL's arrangement iterators downcast their list sentinel in every Boolean
#   operation (a benign report from /usr/include/CGAL), and hgaplan has no virtual functions.
function(hgaplan_sanitize target)
  if(HGAPLAN_SANITIZE AND NOT MSVC)
    set(checks -fsanitize=address,undefined,float-cast-overflow -fno-sanitize=vptr)
    target_compile_options(${target} PUBLIC ${checks} -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC ${checks})
  endif()
endfunction()

# hgaplan_sanitize_light(<target> [<source>...]): under HGAPLAN_SANITIZE, compiles the target (or
# only the given sources of it) at -O0 instead of the sanitizer build's -O1. For code that costs
# much to compile and little to run: argument parsing and JSON reading and writing, whose
# header-only libraries (CLI11, nlohmann_json) take twice the compile time at -O1 for no test time
# the tests would feel. The sanitizers stay on; only the optimisation level differs. Call it in
# the target's directory (sources relative to it). Sources with their own options leave a unity
# batch, so a unity target is given whole.
function(hgaplan_sanitize_light target)
  if(HGAPLAN_SANITIZE AND NOT MSVC)
    if(ARGN)
      set_property(SOURCE ${ARGN} APPEND PROPERTY COMPILE_OPTIONS -O0)
    else()
      target_compile_options(${target} PRIVATE -O0)
    endif()
  endif()
endfunction()
