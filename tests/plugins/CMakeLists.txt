poiplan_add_plugin(test_components SOURCES test_components.cpp NO_INSTALL
                   OUTPUT_DIRECTORY ${TEST_PLUGIN_DIR})
foreach(kind BAD_VERSION BAD_SIZE BAD_FINGERPRINT NO_FINGERPRINT NO_ENTRY)
  string(TOLOWER ${kind} lower)
  poiplan_add_plugin(test_${lower} SOURCES test_bad_manifests.cpp NO_INSTALL
                     OUTPUT_DIRECTORY ${TEST_BAD_PLUGIN_DIR})
  target_compile_definitions(test_${lower} PRIVATE ${kind})
endforeach()
