#pragma once
// Private to the feed capability: what its verbs share (the study's parse with the command line's
// overridden keys, the verbs' flags).
#include <vector>

#include "tdk/app/capability.hpp"
#include "tdk/feeding/spec.hpp"

namespace tdk::app::feed {

/// Reads the feeding sections (feeding::parse_feed_spec) with the invocation's overridden keys;
/// `for_simulation` also records what makes a simulation impossible. Does not call finish().
feeding::FeedSpec parse(const Invocation& inv, io::Section root, bool for_simulation);

/// The verb's study read into a spec and checked (finish() called; [sweep] accepted).
feeding::FeedSpec read(VerbContext& ctx, bool for_simulation);

/// Flags shared by the verbs (each overrides the study key of the same name).
std::vector<Flag> common_flags();

/// The sweep verb (src/app/feed_sweep.cpp).
Verb sweep_verb();

}  // namespace tdk::app::feed
