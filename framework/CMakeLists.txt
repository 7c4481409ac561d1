# libpoiplan: interfaces, plugin loading, configuration, the sequential
# planner, geometry and I/O. No dependency on any plugin.
file(GLOB_RECURSE POIPLAN_FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(poiplan_framework SHARED ${POIPLAN_FRAMEWORK_SOURCES})
add_library(poiplan::framework ALIAS poiplan_framework)
set_target_properties(poiplan_framework PROPERTIES
  OUTPUT_NAME poiplan
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  EXPORT_NAME framework)
target_include_directories(poiplan_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(poiplan_framework PUBLIC cxx_std_17)
target_link_libraries(poiplan_framework
  PUBLIC Eigen3::Eigen
  PRIVATE poiplan_warnings yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json nanoflann::nanoflann
          PkgConfig::CAIRO fcl Threads::Threads ${CMAKE_DL_LIBS})
# The host's interface fingerprint: the same function every plugin's build runs on the headers
# it is compiled against (cmake/poiplanPlugin.cmake).
set(POIPLAN_INTERFACE_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include CACHE INTERNAL "")
poiplan_interface_fingerprint(POIPLAN_HOST_FINGERPRINT ${POIPLAN_INTERFACE_INCLUDE_DIR})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/include/poiplan/plugin.hpp)
target_compile_definitions(poiplan_framework PRIVATE
  POIPLAN_INTERFACE_FINGERPRINT="${POIPLAN_HOST_FINGERPRINT}"
  POIPLAN_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/${POIPLAN_PLUGIN_SUBDIR}"
  POIPLAN_PLUGIN_SUBDIR="${POIPLAN_PLUGIN_SUBDIR}"
  POIPLAN_VERSION="${PROJECT_VERSION}")

install(TARGETS poiplan_framework EXPORT poiplanTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/poiplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
