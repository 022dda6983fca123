# The operator console in headless Chromium (console_browser.py says what it checks): the system
# in simulation from `hexapod-run --hold` with its console, domain 205. Needs Debian's chromium,
# chromium-driver and python3-selenium (tools/setup); skipped (77) without chromium.
add_test(NAME console_browser
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/console_browser.py
          --bin ${PROJECT_BINARY_DIR}/bin --out ${CMAKE_CURRENT_BINARY_DIR}/console_browser
          --domain 205)
set_tests_properties(console_browser PROPERTIES LABELS "console;integration"
  SKIP_RETURN_CODE 77 TIMEOUT 120)
