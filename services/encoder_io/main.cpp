// encoder_io: the config is loaded and validated before anything starts (dds::runService).
#include "encoder_io.hpp"

int main(int argc, char** argv) {
  return hexapod::dds::runService<hexapod::services::EncoderIo>(
      "encoder_io", argc, argv, hexapod::services::loadEncoderIoConfig, {},
      "Reads the six leg-length sensors and publishes hexapod/SensorLengths");
}
