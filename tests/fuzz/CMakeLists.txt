# Fuzz targets (docs/testing.md "Fuzzing and hostile input"). Each fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput and is built twice:
#   fuzz_<name>_replay  always (any compiler, also in the sanitizer build): our driver
#                       replay_main.cpp runs the corpus tests/fuzz/corpus/<name>/ and then a
#                       fixed count of deterministic mutations; ctest's fuzz.<name>;
#   fuzz_<name>         with -DPOIPLAN_FUZZ=ON and clang: a libFuzzer binary with ASan and
#                       UBSan (scripts/fuzz.sh builds and runs them).
set(POIPLAN_FUZZ_RUNS 3000 CACHE STRING "mutated inputs each fuzz.* test runs after its corpus")
set(FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
add_library(poiplan_fuzz_replay OBJECT replay_main.cpp)
target_link_libraries(poiplan_fuzz_replay PRIVATE poiplan_warnings)

function(poiplan_fuzz_target name)
  cmake_parse_arguments(ARG "" "DICT" "LIBRARIES;INCLUDES;DEFINITIONS" ${ARGN})
  set(src ${FUZZ_DIR}/fuzz_${name}.cpp)
  set(variants fuzz_${name}_replay)
  if(POIPLAN_FUZZ_LIBFUZZER)
    list(APPEND variants fuzz_${name})
  endif()
  foreach(target ${variants})
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE poiplan_warnings ${ARG_LIBRARIES})
    target_include_directories(${target} PRIVATE ${FUZZ_DIR} ${ARG_INCLUDES})
    target_compile_definitions(${target} PRIVATE ${ARG_DEFINITIONS})
  endforeach()
  target_link_libraries(fuzz_${name}_replay PRIVATE poiplan_fuzz_replay)
  if(POIPLAN_FUZZ_LIBFUZZER)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_property(GLOBAL APPEND PROPERTY POIPLAN_FUZZ_TARGETS fuzz_${name})
  endif()
  set(dict_args "")
  if(ARG_DICT)
    set(dict_args --dict ${FUZZ_DIR}/${ARG_DICT})
  endif()
  add_test(NAME fuzz.${name}
           COMMAND fuzz_${name}_replay --runs ${POIPLAN_FUZZ_RUNS} --seed 1 ${dict_args}
                   ${FUZZ_DIR}/corpus/${name})
  # Generous: only to end a hang, never a verdict on speed.
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "no invariant violated")
endfunction()

poiplan_fuzz_target(pcd LIBRARIES poiplan_io DICT pcd.dict)
poiplan_fuzz_target(ply LIBRARIES poiplan_io DICT ply.dict)
poiplan_fuzz_target(lzf LIBRARIES poiplan_io INCLUDES ${PROJECT_SOURCE_DIR}/framework/io/src)
poiplan_fuzz_target(trajectory_csv LIBRARIES poiplan_io)
poiplan_fuzz_target(depth_image LIBRARIES poiplan_core)
poiplan_fuzz_target(config LIBRARIES poiplan_experiments DICT yaml.dict
                    DEFINITIONS POIPLAN_TEST_PLUGIN_DIR="${TEST_PLUGIN_DIR}")
add_dependencies(fuzz_config_replay test_components)
if(TARGET fuzz_config)
  add_dependencies(fuzz_config test_components)
endif()
poiplan_fuzz_target(bench_merge LIBRARIES poiplan_experiments DICT json.dict
                    INCLUDES ${PROJECT_SOURCE_DIR}/framework/experiments/src)
if(TARGET poiplan_ros_convert)
  poiplan_fuzz_target(ros_msgs LIBRARIES poiplan_ros_convert)
endif()
