#include "experiments/video.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "controller/reference_registry.h"
#include "engine/file_io.h"
#include "experiments/components.h"
#include "experiments/run.h"
#include "experiments/scenario.h"
#include "render/csv_table.h"
#include "render/run_track.h"
#include "terrain/terrain.h"

namespace ft {
namespace {

namespace fs = std::filesystem;

/// The terrain generator named in scenario.yaml's header ("# terrain generator NAME"), or "".
std::string recordedTerrainGenerator(const fs::path& scenario) {
  std::ifstream f(scenario);
  const std::string tag = "# terrain generator ";
  std::string line;
  while (std::getline(f, line) && line.rfind("#", 0) == 0) {
    if (line.rfind(tag, 0) == 0) return line.substr(tag.size());
  }
  return "";
}

}  // namespace

VideoStats writeRunVideo(const std::string& run_dir, VideoOptions options) {
  const fs::path dir(run_dir);
  const fs::path scenario_file = dir / "scenario.yaml", samples_file = dir / "samples.csv";
  for (const fs::path& p : {scenario_file, samples_file}) {
    if (!fs::exists(p)) {
      throw std::runtime_error(p.string() + ": missing; is " + run_dir + " a run directory?");
    }
  }
  const std::string generator = recordedTerrainGenerator(scenario_file);
  if (generator != Terrain::generatorVersion()) {
    throw std::runtime_error(scenario_file.string() + ": the run's terrain generator is '" +
                             generator + "', this build has '" + Terrain::generatorVersion() +
                             "'; the field cannot be regenerated as the run saw it");
  }
  Scenario sc = Scenario::defaults();
  sc.mergeYamlFile(scenario_file.string());
  const Terrain terrain(fieldTerrainOptions(sc, referenceFrom(sc)));
  const RunTrack track = RunTrack::fromSamples(CsvTable::read(samples_file.string()));
  options.tractor.wheelbase_m = sc.getDouble("vehicle.wheelbase_m");
  options.tractor.antenna_offset_m = sc.getDouble("sensors.gps.antenna_offset_m");
  options.tractor.antenna_height_m = sc.getDouble("sensors.gps.antenna_height_m");
  // FFmpeg picks the container from the extension, so the temporary name ends in .mp4 too.
  const fs::path out = dir / "video.mp4";
  const fs::path tmp = temporaryPath(out.string(), ".mp4");
  try {
    const VideoStats stats = writeVideo(terrain, track, options, tmp.string());
    fs::rename(tmp, out);
    return stats;
  } catch (...) {
    std::error_code ignored;  // the error in flight says what went wrong
    fs::remove(tmp, ignored);
    throw;
  }
}

}  // namespace ft
