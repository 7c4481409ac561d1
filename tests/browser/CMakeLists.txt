# The browser test of `poiplan view` (docs/view.md): headless Chromium opens a plan, a flight and
# a bench page from file:// and checks them against the runs' files. SKIP (77) without Chromium,
# chromedriver, Python's selenium or three.js (Debian: chromium chromium-driver python3-selenium
# libjs-three, all in scripts/setup.sh). Debian's Python, where python3-selenium installs.
if(EXISTS /usr/bin/python3)
  set(POIPLAN_BROWSER_PYTHON /usr/bin/python3)
else()
  find_program(POIPLAN_BROWSER_PYTHON python3)
endif()
add_test(NAME browser.view_pages
         COMMAND ${POIPLAN_BROWSER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/view_test.py $<TARGET_FILE:poiplan>
                 ${CMAKE_CURRENT_BINARY_DIR}/work --configs ${PROJECT_SOURCE_DIR}/configs)
# TIMEOUT: about 15 s (runs ~8 s, Chromium ~6 s); a hang guard only.
set_tests_properties(browser.view_pages PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# Bad input to the view: a folder that is no run, and three.js missing (exit 2, one line naming
# the fix). poiplan_cli_test, EXPECT, POIPLAN_EXE, TP and CLI_DATA come from tests/CMakeLists.txt.
set(VIEW_OUT ${CMAKE_CURRENT_BINARY_DIR}/view_cli)
file(MAKE_DIRECTORY ${VIEW_OUT}/empty)
poiplan_cli_test(view_not_a_run_folder 2
                 "poiplan view '.*empty': the folder has no report.json \\(plan\\), flight.csv \\(fly\\) or trials.csv \\(bench\\)"
                 ${POIPLAN_EXE} ${TP} view ${VIEW_OUT}/empty)
poiplan_cli_test(view_without_three_js 2
                 "cannot read three.js for the 3-D view \\('/nonexistent/three/three.min.js'\\): install Debian's libjs-three"
                 env POIPLAN_THREE_JS_DIR=/nonexistent/three ${POIPLAN_EXE} ${TP} plan ${CLI_DATA}/good.yaml
                 --view --out ${VIEW_OUT}/no_three --set scene.size=[8,8,3] --set query.start=[-3,0,1.5]
                 --set query.goal=[3,0,1.5] ${UNTIMED_PLANNER})
