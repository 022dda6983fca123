// controller: the config is loaded and validated before anything starts (dds::runService).
#include "controller.hpp"

int main(int argc, char** argv) {
  return hexapod::dds::runService<hexapod::services::Controller>(
      "controller", argc, argv, hexapod::services::loadControllerConfig, {},
      "The decoupled-sensor control law: actuator forces from the platform state and the setpoint");
}
