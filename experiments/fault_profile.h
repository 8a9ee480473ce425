#pragma once
// Fault campaigns (docs/design.md, section 10, "Fault campaigns"): a named profile draws, per run
// and from the run's seed alone, a combination of faults as scenario keys, so the run's
// scenario.yaml replays the faulted run bit for bit. The draws come from their own stream
// (RandomStream(run seed, "batch.faults")), so the noise, terrain and every other stream of the
// run are those of the same seed without faults.
//
// Profile "random": each of the faults below is drawn with probability 0.35 (the QP cap 0.15; at
// least one fault per run), at a start uniform in [20, 120) s:
//   GPS dropout 1-30 s; RTK float episode 2-20 s with a bias of up to 0.5 m per axis; multipath
//   jump 0.2-5 s of 0.5-5 m; non-finite readings (NaN or +inf) of one sensor for 0.2-5 s; one
//   sensor stale (value and time stamp held) for 0.4-5 s; one actuation sensor stuck for 1-20 s;
//   a steering-angle (up to 3 deg) or wheel-speed (up to 0.3 m/s) bias for the whole run; the
//   actuators frozen or saturated for 0.5-10 s; an NMPC QP iteration cap of 2-30 for the
//   whole run; a start offset of up to 10 m and 90 deg. From a stream of its own
//   (RandomStream(run seed, "batch.faults.reference_restart")), with probability 0.15: the
//   reference restarting (jumping back to its start) at a time uniform in [20, 120) s.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/scenario_key.h"

namespace ft {

/// The profiles `batch --faults` takes.
const std::vector<std::string>& faultProfiles();

/// The fault settings (key, value text) of profile `profile` for the run seed. "none" gives none.
/// Throws ScenarioError naming --faults for an unknown profile.
std::vector<std::pair<std::string, std::string>> drawFaultProfile(const std::string& profile,
                                                                  std::uint64_t run_seed,
                                                                  const std::string& controller);

/// One fault of a resolved scenario: its name, and the window it acts in; end_s is +inf for a
/// fault that lasts the whole run.
struct FaultWindow {
  std::string name;
  double start_s = 0.0;
  double end_s = 0.0;
};

/// The faults a resolved scenario holds (any scenario, drawn or written by hand).
std::vector<FaultWindow> faultWindows(const ScenarioReader& sc);

}  // namespace ft
