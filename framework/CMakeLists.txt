# The framework's libraries, one folder each, layered by dependency (docs/architecture.md):
#
#   core         libpoiplan              interfaces, types, parameters and configuration,
#                                        plugin loading, trajectories and fitting, safety
#                                        check, SequentialPlanner. Public: Eigen only.
#   io           libpoiplan_io           point clouds (PCD, PLY), trajectory.csv, atomic files
#   sim          libpoiplan_sim          scenes, ground truth, metrics, sensors, flight simulator
#   render       libpoiplan_render       the cairo toolkit: top views, bar and line charts
#   experiments  libpoiplan_experiments  the plan, fly and bench jobs and their sections
#
# Each library depends only on those above it (render needs neither sim nor experiments); every third-party dependency but Eigen is
# private to the one library that uses it. Plugins link the core only.

# poiplan_add_library(NAME <folder> EXPORT <component> [PUBLIC libs...] [PRIVATE libs...])
function(poiplan_add_library folder)
  cmake_parse_arguments(ARG "" "OUTPUT_NAME" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/src/*.cpp)
  set(target poiplan_${folder})
  add_library(${target} SHARED ${sources})
  add_library(poiplan::${folder} ALIAS ${target})
  if(NOT ARG_OUTPUT_NAME)
    set(ARG_OUTPUT_NAME poiplan_${folder})
  endif()
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME ${ARG_OUTPUT_NAME}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    EXPORT_NAME ${folder})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${folder}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE poiplan_warnings ${ARG_PRIVATE})
  install(TARGETS ${target} EXPORT poiplan-${folder}-targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${folder}/include/poiplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT poiplan-${folder}-targets NAMESPACE poiplan::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/poiplan)
endfunction()

poiplan_add_library(core OUTPUT_NAME poiplan
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp Threads::Threads ${CMAKE_DL_LIBS})
poiplan_add_library(io
  PUBLIC poiplan_core
  PRIVATE spdlog::spdlog)
poiplan_add_library(sim
  PUBLIC poiplan_core poiplan_io
  PRIVATE spdlog::spdlog nanoflann::nanoflann)
poiplan_add_library(render
  PUBLIC poiplan_core
  PRIVATE poiplan_io PkgConfig::CAIRO spdlog::spdlog)
poiplan_add_library(experiments
  PUBLIC poiplan_core poiplan_sim
  PRIVATE poiplan_io poiplan_render spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads)

# The host's interface fingerprint: computed at build time by the same code every plugin's build
# runs, on what the core's compiler sees of the interface headers (cmake/poiplanPlugin.cmake).
set(POIPLAN_INTERFACE_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/core/include CACHE INTERNAL "")
poiplan_target_fingerprint(poiplan_core)
poiplan_fingerprint_depends(poiplan_core ${POIPLAN_INTERFACE_INCLUDE_DIR})
target_compile_definitions(poiplan_core PRIVATE
  POIPLAN_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/${POIPLAN_PLUGIN_SUBDIR}"
  POIPLAN_PLUGIN_SUBDIR="${POIPLAN_PLUGIN_SUBDIR}"
  POIPLAN_VERSION="${PROJECT_VERSION}")
target_compile_definitions(poiplan_experiments PRIVATE POIPLAN_VERSION="${PROJECT_VERSION}")
