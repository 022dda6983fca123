// CommandLog: the checks every command passes before its kind is looked at, and the acks and
// events the planner produced.
#include "planner_impl.hpp"

#include <algorithm>
#include <cmath>

namespace hexapod::tcs {

namespace {

// Duplicate detection remembers this many (sender, id) pairs: an id reused after 256 other
// commands is not recognised (senders number their commands upwards).
constexpr std::size_t kRecentIds = 256;

}  // namespace

std::string CommandLog::admit(const Command& c, double now) {
  if (c.id == 0) return "command_id 0 is invalid (must be > 0)";
  if (c.sender.empty()) return "sender is empty (name the sender)";
  const auto key = std::make_pair(c.sender, c.id);
  if (std::find(recent_ids_.begin(), recent_ids_.end(), key) != recent_ids_.end())
    return fmt::format("duplicate command_id {} from this sender", c.id);
  recent_ids_.push_back(key);
  if (recent_ids_.size() > kRecentIds) recent_ids_.pop_front();
  if (!std::isfinite(c.valid_until)) return "malformed: valid_until is not finite";
  if (c.valid_until > 0 && c.valid_until < now)
    return fmt::format("too late: valid until {:.3f} s, received at {:.3f} s ({:.3f} s late)",
                       c.valid_until, now, now - c.valid_until);
  return {};
}

void CommandLog::ack(const CommandRef& r, AckResult res, const std::string& reason) {
  acks_.push_back(Ack{r.id, r.sender, res, reason, {}});
}

void CommandLog::accept(const CommandRef& r, const MotionPlan& plan) {
  acks_.push_back(Ack{r.id, r.sender, AckResult::Accepted, {}, plan});
}

void CommandLog::reject(const Command& c, const std::string& reason) {
  acks_.push_back(Ack{c.id,
                      c.sender,
                      AckResult::Rejected,
                      std::string(toString(c.kind)) + " rejected: " + reason,
                      {}});
}

void CommandLog::event(PlannerState from, PlannerState to, std::uint64_t cmd,
                       const std::string& text, double now) {
  events_.push_back(Event{from, to, cmd, text, now});
}

std::vector<Ack> CommandLog::takeAcks() {
  std::vector<Ack> out;
  out.swap(acks_);
  return out;
}

std::vector<Event> CommandLog::takeEvents() {
  std::vector<Event> out;
  out.swap(events_);
  return out;
}

}  // namespace hexapod::tcs
