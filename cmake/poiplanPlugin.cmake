# poiplan_add_plugin(NAME SOURCES src... [LIBRARIES lib...] [NO_INSTALL] [OUTPUT_DIRECTORY dir])
#
# Builds one poiplan plugin: a MODULE library (a shared object meant for dlopen)
# named libpoiplan_<NAME>.so that links against the poiplan framework. In the
# poiplan tree it lands in the build tree's plugin folder and installs beside
# the bundled plugins; from an outside project it lands in the project's own
# build folder (point `--plugin-path` or POIPLAN_PLUGIN_PATH at it) and installs
# into ${CMAKE_INSTALL_LIBDIR}/poiplan/plugins of that project's prefix.
function(poiplan_add_plugin NAME)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "poiplan_add_plugin(${NAME}): SOURCES is empty")
  endif()
  add_library(${NAME} MODULE ${ARG_SOURCES})
  if(TARGET poiplan::framework)
    target_link_libraries(${NAME} PRIVATE poiplan::framework ${ARG_LIBRARIES})
  else()
    target_link_libraries(${NAME} PRIVATE poiplan_framework poiplan_warnings ${ARG_LIBRARIES})
  endif()
  set_target_properties(${NAME} PROPERTIES
    OUTPUT_NAME poiplan_${NAME}
    PREFIX lib
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${NAME} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  elseif(DEFINED POIPLAN_PLUGIN_BUILD_DIR)
    set_target_properties(${NAME} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${POIPLAN_PLUGIN_BUILD_DIR})
  endif()
  if(NOT ARG_NO_INSTALL)
    if(DEFINED POIPLAN_PLUGIN_INSTALL_DIR AND NOT IS_ABSOLUTE "${POIPLAN_PLUGIN_INSTALL_DIR}")
      set(dest ${POIPLAN_PLUGIN_INSTALL_DIR})
    else()
      include(GNUInstallDirs)
      set(dest ${CMAKE_INSTALL_LIBDIR}/poiplan/plugins)
    endif()
    install(TARGETS ${NAME} LIBRARY DESTINATION ${dest})
    # The bundled plugins, so that tests can depend on all of them.
    set_property(GLOBAL APPEND PROPERTY POIPLAN_BUNDLED_PLUGINS ${NAME})
  endif()
endfunction()
