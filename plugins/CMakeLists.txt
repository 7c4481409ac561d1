# Each folder here is one plugin shared object (poiplan_add_plugin), except
# folders whose name ends in `_common`: static libraries shared by several
# plugins, added first so that their targets exist for the plugins using them.
file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
set(common_dirs "")
set(plugin_dirs "")
foreach(child ${children})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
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
