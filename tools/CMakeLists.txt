# Command-line tools; every executable lands in build/bin/.
foreach(dir hexapod-kin hexapod-design hexapod-bench hexapodctl hexapod-log)
  hexapod_add_subdirectory(tools/${dir})
endforeach()
