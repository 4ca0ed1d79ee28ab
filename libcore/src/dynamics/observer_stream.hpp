#pragma once
// What the backends' observer streams share (builtin_backend.cpp, creep_loop.cpp): internal to libcore.
#include "creepkit/core/dynamics/backend.hpp"

#include <algorithm>
#include <span>
#include <vector>

namespace creepkit::core::detail {

inline Action strongest(std::span<Observer* const> observers, const Progress& p) {
  Action a = Action::kContinue;
  for (Observer* o : observers) a = std::max(a, o->on_progress(p));
  return a;
}

// The contacts of a frame from an evaluation's contact list.
inline std::vector<Contact> frame_contacts(const Evaluation& ev) {
  std::vector<Contact> contacts;
  contacts.reserve(ev.contacts.size());
  for (const auto& c : ev.contacts) contacts.push_back({c.i, c.j, c.volume, c.force});
  return contacts;
}

}  // namespace creepkit::core::detail
