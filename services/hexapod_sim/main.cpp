// hexapod_sim: the config is loaded and validated before anything starts (dds::runService).
#include "hexapod_sim.hpp"

int main(int argc, char** argv) {
  return hexapod::dds::runService<hexapod::services::HexapodSim>(
      "hexapod_sim", argc, argv, hexapod::services::loadHexapodSimConfig, {},
      "The simulated hexapod hardware behind encoder_io and actuator_io (plant, sensors, "
      "actuators)");
}
