# hbmpc_forbid_links(<target> FORBIDDEN <lib>...): fails configuration when any of the forbidden
# libraries is reachable from <target> through its link libraries, naming the path that reaches it,
# and prints what <target> links (the whole transitive set). Call it once every target is defined
# (a name not yet defined looks like a plain library and is not followed).
#
# Both LINK_LIBRARIES (what the target links) and INTERFACE_LINK_LIBRARIES (what it passes on;
# for a static library its PRIVATE links appear there as $<LINK_ONLY:...>) are followed, since a
# static library's dependencies all end up in the executable.

function(_hbmpc_link_children target out)
  set(children "")
  foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
    get_target_property(libs ${target} ${property})
    if(NOT libs)
      continue()
    endif()
    foreach(lib IN LISTS libs)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" lib "${lib}")
      if(lib MATCHES "^\\$<" OR lib MATCHES "^-")
        continue()  # another generator expression or a linker flag: not a library of ours
      endif()
      if(TARGET ${lib})
        get_target_property(aliased ${lib} ALIASED_TARGET)
        if(aliased)
          set(lib ${aliased})
        endif()
      endif()
      list(APPEND children ${lib})
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES children)
  set(${out} "${children}" PARENT_SCOPE)
endfunction()

function(hbmpc_forbid_links target)
  cmake_parse_arguments(ARG "" "" "FORBIDDEN" ${ARGN})
  # Breadth first, remembering how each library was reached, so that a failure shows the path.
  set(queue ${target})
  set(seen ${target})
  set(via_${target} ${target})
  set(reached "")
  while(queue)
    list(POP_FRONT queue current)
    if(NOT TARGET ${current})
      continue()
    endif()
    _hbmpc_link_children(${current} children)
    foreach(child IN LISTS children)
      if(child IN_LIST seen)
        continue()
      endif()
      list(APPEND seen ${child})
      list(APPEND queue ${child})
      list(APPEND reached ${child})
      set(via_${child} "${via_${current}} -> ${child}")
      if(child IN_LIST ARG_FORBIDDEN)
        message(FATAL_ERROR
                "${target} must not link ${child}, but does: ${via_${child}}. "
                "See cmake/LinkGraph.cmake and the call that forbids it.")
      endif()
    endforeach()
  endwhile()
  list(FILTER reached INCLUDE REGEX "^hbmpc_")
  list(SORT reached)
  list(JOIN reached " " reached_text)
  message(STATUS "${target} links (hbmpc libraries, transitively): ${reached_text}")
endfunction()
