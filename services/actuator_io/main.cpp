// actuator_io: the config is loaded and validated before anything starts (dds::runService).
#include "actuator_io.hpp"

int main(int argc, char** argv) {
  return hexapod::dds::runService<hexapod::services::ActuatorIo>(
      "actuator_io", argc, argv, hexapod::services::loadActuatorIoConfig, {},
      "Drives the six actuators from hexapod/ActuatorCommand");
}
