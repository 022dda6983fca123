# hexapod_cli_docs(<target>): after <target> is built, runs it with --generate-man and
# --generate-bash-completion (hexapod::cli) into build/share/, and installs both with the
# executable (a service: the executable only, to libexec/hexapod). The pages come from the
# definitions the program parses with, so they cannot drift.
function(hexapod_cli_docs target)
  set(man ${PROJECT_BINARY_DIR}/share/man/man1/${target}.1)
  set(completion ${PROJECT_BINARY_DIR}/share/bash-completion/completions/${target})
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${target}> -DARG=--generate-man -DOUT=${man}
            -P ${PROJECT_SOURCE_DIR}/cmake/HexapodRunToFile.cmake
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${target}> -DARG=--generate-bash-completion
            -DOUT=${completion} -P ${PROJECT_SOURCE_DIR}/cmake/HexapodRunToFile.cmake
    # The package ships pages compressed (Debian policy); -n: no name or time in the header,
    # so that the same page gives the same bytes.
    COMMAND gzip -9nkf ${man}
    COMMENT "man page and bash completion of ${target}"
    VERBATIM)
  # The package's layout (docs/package.md): services are started by their units or hexapod-run,
  # not by hand, so they go to libexec/hexapod with their short names (no man page, no
  # completion: --help); the tools to bin.
  if(CMAKE_CURRENT_SOURCE_DIR MATCHES "/services/")
    install(TARGETS ${target} RUNTIME DESTINATION libexec/hexapod)
    set_property(GLOBAL APPEND PROPERTY HEXAPOD_SERVICES ${target})
  else()
    install(TARGETS ${target} RUNTIME DESTINATION bin)
    install(FILES ${man}.gz DESTINATION share/man/man1)
    install(FILES ${completion} DESTINATION share/bash-completion/completions)
  endif()
endfunction()
