# poiplan_add_plugin(NAME SOURCES src... [LIBRARIES lib...] [NO_INSTALL] [OUTPUT_DIRECTORY dir])
#
# Builds one poiplan plugin: a MODULE library (a shared object meant for dlopen)
# named libpoiplan_<NAME>.so that links against the poiplan core (libpoiplan). In the
# poiplan tree it lands in the build tree's plugin folder and installs beside
# the bundled plugins; from an outside project it lands in the project's own
# build folder (point `--plugin-path` or POIPLAN_PLUGIN_PATH at it) and installs
# into ${CMAKE_INSTALL_LIBDIR}/poiplan/plugins of that project's prefix.
# The interface headers a plugin is compiled against (plugin.hpp and everything of poiplan it
# includes). Their contents make the interface fingerprint in every plugin's manifest, so that
# the loader refuses a plugin built against other headers, even when no size changed.
set(POIPLAN_INTERFACE_HEADERS component.hpp deadline.hpp map.hpp optimizer.hpp params.hpp
    plugin.hpp searcher.hpp trajectory.hpp types.hpp)

# poiplan_interface_fingerprint(OUT INCLUDE_DIR): the first 16 hex digits of the SHA-256 of the
# interface headers under INCLUDE_DIR/poiplan.
function(poiplan_interface_fingerprint out include_dir)
  set(all "")
  foreach(h ${POIPLAN_INTERFACE_HEADERS})
    if(NOT EXISTS "${include_dir}/poiplan/${h}")
      message(FATAL_ERROR "poiplan: interface header ${include_dir}/poiplan/${h} not found")
    endif()
    file(READ "${include_dir}/poiplan/${h}" text)
    string(APPEND all "${h}\n${text}")
  endforeach()
  string(SHA256 hash "${all}")
  string(SUBSTRING "${hash}" 0 16 hash)
  set(${out} "${hash}" PARENT_SCOPE)
endfunction()

function(poiplan_add_plugin NAME)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "poiplan_add_plugin(${NAME}): SOURCES is empty")
  endif()
  add_library(${NAME} MODULE ${ARG_SOURCES})
  # The core only: a plugin sees the interfaces, never the I/O, simulation or rendering.
  if(TARGET poiplan::core AND NOT TARGET poiplan_core)
    target_link_libraries(${NAME} PRIVATE poiplan::core ${ARG_LIBRARIES})
    get_target_property(include_dirs poiplan::core INTERFACE_INCLUDE_DIRECTORIES)
  else()
    target_link_libraries(${NAME} PRIVATE poiplan_core poiplan_warnings ${ARG_LIBRARIES})
    set(include_dirs ${POIPLAN_INTERFACE_INCLUDE_DIR})
  endif()
  # The fingerprint of the headers this plugin is compiled against.
  set(interface_dir "")
  foreach(d ${include_dirs})
    if(NOT interface_dir AND EXISTS "${d}/poiplan/plugin.hpp")
      set(interface_dir "${d}")
    endif()
  endforeach()
  if(NOT interface_dir)
    message(FATAL_ERROR "poiplan_add_plugin(${NAME}): no poiplan/plugin.hpp in ${include_dirs}")
  endif()
  poiplan_interface_fingerprint(fingerprint "${interface_dir}")
  target_compile_definitions(${NAME} PRIVATE POIPLAN_INTERFACE_FINGERPRINT="${fingerprint}")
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
