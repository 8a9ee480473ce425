// Fuzz target: samples.csv as the renderer reads it (render/csv_table.h CsvTable::parse, then
// render/run_track.h RunTrack::fromSamples, the video's track, and its interpolation at()).
// Contract: a track of at least two samples whose at() answers over and beyond its time span; or
// CsvError naming the file and line, or the track's std::runtime_error naming what is wrong.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "render/csv_table.h"
#include "render/run_track.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string source = "samples.csv";
  try {
    const ft::CsvTable table = ft::CsvTable::parse(ft::fuzz::text(data, size), source);
    const ft::RunTrack track = ft::RunTrack::fromSamples(table);
    if (track.size() < 2) ft::fuzz::broken("a track of fewer than two samples");
    const double t0 = track.startTime(), t1 = track.endTime();
    for (const double w : {-0.5, 0.0, 0.25, 0.5, 0.999, 1.0, 1.5}) track.at(t0 + w * (t1 - t0));
  } catch (const ft::CsvError& e) {
    ft::fuzz::expectNamed(e.what(), source + ":");
  } catch (const std::runtime_error& e) {
    // RunTrack's own checks (too few samples, times that do not increase) name no line.
    if (std::string(e.what()).empty()) ft::fuzz::broken("an empty error message");
  } catch (...) {
    ft::fuzz::broken("samples.csv: not a CsvError or runtime_error",
                     ft::fuzz::unexpected(std::current_exception()));
  }
  return 0;
}
