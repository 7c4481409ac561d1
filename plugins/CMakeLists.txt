# Each folder here is one plugin shared object (poiplan_add_plugin), except
# folders whose name ends in `_common`: static libraries shared by several
# plugins, added first so that their targets exist for the plugins using them.
# -DPOIPLAN_SKIP_PLUGINS="ompl_planners;ipopt" leaves folders out (e.g. on a
# machine without one of their dependencies).
# Everything here is compiled with hidden visibility, the static libraries too: a plugin
# exports its entry point alone (poiplan_add_plugin adds a version script for the rest;
# tests/cli/plugin_symbols.sh checks it).
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(POIPLAN_SKIP_PLUGINS "" CACHE STRING "plugin folders not to build (;-separated)")
file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
set(common_dirs "")
set(plugin_dirs "")
foreach(child ${children})
  if(child IN_LIST POIPLAN_SKIP_PLUGINS)
    message(STATUS "poiplan: skipping plugins/${child} (POIPLAN_SKIP_PLUGINS)")
  elseif(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    if(child MATCHES "_common$")
      list(APPEND common_dirs ${child})
    else()
      list(APPEND plugin_dirs ${child})
    endif()
  endif()
endforeach()
foreach(child ${common_dirs} ${plugin_dirs})
  add_subdirectory(${child})
endforeach()
