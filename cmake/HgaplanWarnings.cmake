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
