// Fuzz target: reference paths read from CSV (Reference::fromCsv, controller/reference.h).
// Contract: a reference of at least two points in order of arc length, whose queries (at, atS,
// project) answer; or ReferenceError naming the file (and the line where one is at fault).

#include <cstddef>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "controller/reference.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = (ft::fuzz::scratchDir() / "reference.csv").string();
  ft::fuzz::writeInput(path, ft::fuzz::text(data, size));
  try {
    const ft::Reference ref = ft::Reference::fromCsv(path, 1.5);
    ft::fuzz::expectNothingWritten({"reference.csv"});
    const auto& points = ref.points();
    if (points.size() < 2) ft::fuzz::broken("a reference of fewer than two points");
    for (std::size_t i = 1; i < points.size(); ++i) {
      if (!(points[i].s_m >= points[i - 1].s_m)) ft::fuzz::broken("arc length out of order");
    }
    for (const double w : {-1.0, 0.0, 0.37, 1.0, 2.0}) {
      ref.at(w * ref.duration_s());
      ref.atS(w * ref.length_m());
      ref.project(Eigen::Vector2d(points.front().x_m + w, points.back().y_m - w), w * ref.length_m(),
                  5.0);
    }
  } catch (const ft::ReferenceError& e) {
    ft::fuzz::expectNamed(e.what(), path);
    ft::fuzz::expectNothingWritten({"reference.csv"});
  } catch (...) {
    ft::fuzz::broken("reference CSV: not a ReferenceError",
                     ft::fuzz::unexpected(std::current_exception()));
  }
  return 0;
}
