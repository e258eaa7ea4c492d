# hgaplan_unity_groups(<target> <group> <source>... [<group> <source>...]): a unity build of
# <target> in the named batches (a batch name is any word not ending in .cpp; sources are relative
# to the current source directory). Sources listed in no batch are compiled alone. A new source
# in a batch must not redefine a name another source of the batch defines in an anonymous
# namespace (the batch is one translation unit). HGAPLAN_UNITY_BUILD=OFF compiles every source alone.
function(hgaplan_unity_groups target)
  if(NOT HGAPLAN_UNITY_BUILD)
    return()
  endif()
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  get_target_property(sources ${target} SOURCES)
  set(group "")
  foreach(arg IN LISTS ARGN)
    if(arg MATCHES "\\.cpp$")
      get_filename_component(path "${arg}" ABSOLUTE)
      if(NOT path IN_LIST sources)
        message(FATAL_ERROR "hgaplan_unity_groups(${target}): ${arg} is not a source of ${target}")
      endif()
      set_source_files_properties("${path}" PROPERTIES UNITY_GROUP "${target}_${group}")
    else()
      set(group "${arg}")
    endif()
  endforeach()
endfunction()
