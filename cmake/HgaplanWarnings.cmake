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
# executable linking the core gets the sanitizer runtime too.
function(hgaplan_sanitize target)
  if(HGAPLAN_SANITIZE AND NOT MSVC)
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()
