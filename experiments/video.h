#pragma once
// `fieldtrack video DIR` and `fieldtrack run --video` (docs/design.md, sections 10 and 12): the
// video of a recorded run, made from its files only — samples.csv for the motion and scenario.yaml
// for the field, regenerated from the recorded seed by the same terrain generator (its version is
// recorded in scenario.yaml and must match this build's).

#include <string>

#include "render/video.h"

namespace ft {

/// Renders run_dir/video.mp4 (written under a temporary name, then renamed into place). The
/// tractor's wheelbase and antenna position come from the recorded scenario. Throws
/// ScenarioError for a scenario.yaml that does not read back, CsvError for a malformed
/// samples.csv, std::runtime_error naming the file for a missing file or a terrain generator other
/// than this build's, GlError when the GL backend is unavailable.
VideoStats writeRunVideo(const std::string& run_dir, VideoOptions options);

}  // namespace ft
