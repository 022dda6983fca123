# Command-line tools; every executable lands in build/bin/. Every folder listed must have a
# CMakeLists.txt. (tools/hexapod-log and tools/hexapod-run, if plain files, are wrapper scripts.)
foreach(dir timer-probe hexapod-kin hexapod-design hexapod-bench hexapodctl hexapod-log-src hexapod-run-src
    fault-net)
  hexapod_add_subdirectory(tools/${dir})
endforeach()
