# DDS-Security as data: the Fast DDS <propertiesPolicy> of an identity made by tools/hexapod-pki
# (plain strings, no DDS) and the start-up check of its files with OpenSSL, so a bad key,
# certificate or signed document stops a service with a message naming the file (Fast DDS only
# fails participant creation, silently at its default log level). docs/security.md.
find_package(OpenSSL REQUIRED)
add_library(hexapod_security
  src/properties.cpp
  src/check.cpp
)
add_library(hexapod::security ALIAS hexapod_security)
target_include_directories(hexapod_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hexapod_security PRIVATE OpenSSL::Crypto)
