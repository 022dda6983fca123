# hexapod_cli_docs(<target>): after <target> is built, runs it with --generate-man and
# --generate-bash-completion (hexapod::cli) into build/share/, and installs both with the
# executable. The pages come from the definitions the program parses with, so they cannot drift.
function(hexapod_cli_docs target)
  set(man ${PROJECT_BINARY_DIR}/share/man/man1/${target}.1)
  set(completion ${PROJECT_BINARY_DIR}/share/bash-completion/completions/${target})
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${target}> -DARG=--generate-man -DOUT=${man}
            -P ${PROJECT_SOURCE_DIR}/cmake/HexapodRunToFile.cmake
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${target}> -DARG=--generate-bash-completion
            -DOUT=${completion} -P ${PROJECT_SOURCE_DIR}/cmake/HexapodRunToFile.cmake
    COMMENT "man page and bash completion of ${target}"
    VERBATIM)
  install(TARGETS ${target} RUNTIME DESTINATION bin)
  install(FILES ${man} DESTINATION share/man/man1)
  install(FILES ${completion} DESTINATION share/bash-completion/completions)
endfunction()
