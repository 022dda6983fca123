# recorder: records every topic of the domain (README.md).
add_executable(recorder main.cpp recorder.cpp writer_thread.cpp gettid_cache.cpp recorder_config.proto)
protobuf_generate(TARGET recorder LANGUAGE cpp APPEND_PATH)
target_include_directories(recorder PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(recorder PRIVATE hexapod::telemetry hexapod::telemetry_dds hexapod::config
  hexapod::idl_types fastrtps spdlog::spdlog ${CMAKE_DL_LIBS})
# gettid_cache.cpp: the executable's syscall() must be in its dynamic symbol table so that it
# binds before libc's for libfastrtps (see that file).
target_link_options(recorder PRIVATE "LINKER:--export-dynamic-symbol=syscall")
# Health is published with the project's generated type when idl/ is part of the build.
if(TARGET hexapod_idl)
  target_link_libraries(recorder PRIVATE hexapod::idl)
  target_compile_definitions(recorder PRIVATE HEXAPOD_RECORDER_HEALTH)
endif()
