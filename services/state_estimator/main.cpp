// state_estimator: the config is loaded and validated before anything starts (dds::runService).
#include "state_estimator.hpp"

int main(int argc, char** argv) {
  return hexapod::dds::runService<hexapod::services::StateEstimator>(
      "state_estimator", argc, argv, hexapod::services::loadStateEstimatorConfig, {},
      "Forward kinematics: the platform pose (hexapod/PlatformState) from each SensorLengths "
      "sample");
}
