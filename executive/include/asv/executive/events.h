// Executive events (macro-action start/end, method selection, user commands,
// mode switches, replan / brake / escape decisions): typed records with
// simulated time, collected by an EventLog. The app writes them as events.jsonl
// (one JSON object per event: {"t": seconds, "type": ..., fields...}).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "asv/core/time.h"

namespace asv::executive {

using EventValue = std::variant<std::string, double, std::int64_t, bool>;

struct Event {
  SimTimeNs t = 0;
  std::string type;  // snake_case: "macro_start", "macro_end", "user_command", ...
  std::vector<std::pair<std::string, EventValue>> fields;

  Event& Add(std::string key, EventValue v) {
    fields.emplace_back(std::move(key), std::move(v));
    return *this;
  }
  // The value of a field, or nullptr.
  const EventValue* Find(const std::string& key) const {
    for (const auto& [k, v] : fields) {
      if (k == key) return &v;
    }
    return nullptr;
  }
};

// An append-only list of events in order of occurrence. Not thread-safe: owned
// by the closed-loop thread.
class EventLog {
 public:
  Event& Emit(SimTimeNs t, std::string type) {
    events_.push_back(Event{t, std::move(type), {}});
    return events_.back();
  }
  const std::vector<Event>& events() const { return events_; }
  int Count(const std::string& type) const {
    int n = 0;
    for (const auto& e : events_) n += e.type == type;
    return n;
  }

 private:
  std::vector<Event> events_;
};

}  // namespace asv::executive
