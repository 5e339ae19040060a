// Why a run blew up, in one sentence for its summary (docs/USAGE.md "Blow-ups").
#pragma once

#include <string>
#include <string_view>

#include "core/engine.hpp"

namespace sedonset {

/// The message of a run whose largest overlap fraction exceeded `limit`: where (two grains
/// or a grain and the floor), the speed of the impact, the fastest grain, and what to
/// raise: the contact.stiffness at which an impact at that speed would overlap at most
/// `target` (contact.auto_overlap's default), from the exact damped-spring maximum.
/// `extra` is the protocol's own hint (an onset ramp: lower onset.theta_max).
template <int D>
std::string blowup_message(const Engine<D>& e, double limit, double target = 0.1, std::string_view extra = "");

}  // namespace sedonset
