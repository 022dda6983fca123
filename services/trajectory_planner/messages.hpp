#pragma once
// Conversions between the TCS-interface messages (idl/) and the planner's plain structs.
// Bounded strings are cut to their IDL bound; enum values out of range pass through as
// numbers so the planner can reject them by name.
#include "hexapod/dds/topics.hpp"
#include "hexapod/tcs/planner.hpp"

#include <functional>
#include <string>

namespace hexapod::services {

void toMsg(const Pose& p, msg::PlatformPose& out);
/// wall_to_planner maps a wall-clock ns timestamp to the planner clock (s).
tcs::Command toCommand(const msg::HexapodCommand& c,
                       const std::function<double(std::uint64_t)>& wall_to_planner);
tcs::TrackSample toSample(const msg::TrackTarget& s, double planner_time);
msg::CommandAck toMsg(const tcs::Ack& a);
msg::HexapodEvent toMsg(const tcs::Event& e);
void toMsg(const tcs::Status& s, msg::HexapodStatus& out);

}  // namespace hexapod::services
