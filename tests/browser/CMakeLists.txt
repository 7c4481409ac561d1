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
