# Hardware IO without DDS: the encoder and actuator driver interfaces, sensor validation
# (range, rate of change, status bits, per channel) and actuator command limiting and
# watchdog. What encoder_io and actuator_io run; unit-tested with fake drivers.
add_library(hexapod_io
  src/encoder.cpp
  src/actuator.cpp
  src/actuator_health.cpp
)
add_library(hexapod::io ALIAS hexapod_io)
target_include_directories(hexapod_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
