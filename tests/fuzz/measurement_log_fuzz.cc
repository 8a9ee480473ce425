// Fuzz target: the measurement log (parseMeasurementLog, engine/measurement_log.h), what
// `fieldtrack replay` reads. Contract: a log whose time stamps strictly increase and whose
// samples, written back with the format's own writer (measurementLogHeader, measurementLogRow),
// read again to the same bits; or MeasurementLogError naming the source, with the line where a
// line is at fault.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "engine/measurement_log.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Whether two samples hold the same reading, bit for bit where the format keeps it. A reading
// that is not valid may hold any value (it is written as nan), so only valid ones are compared.
bool sameSample(const ft::LogSample& a, const ft::LogSample& b) {
  const ft::Measurement &p = a.y, &q = b.y;
  bool same = sameBits(p.t_s, q.t_s) && p.gps_valid == q.gps_valid &&
              sameBits(p.delta_rad, q.delta_rad) && sameBits(p.u1_mps, q.u1_mps) &&
              sameBits(p.u2_radps, q.u2_radps) && p.imu_valid == q.imu_valid &&
              sameBits(a.command.u1_mps, b.command.u1_mps) &&
              sameBits(a.command.u2_radps, b.command.u2_radps) && a.command.brake == b.command.brake;
  if (p.gps_valid) same = same && sameBits(p.gps_W_m.x(), q.gps_W_m.x()) &&
                          sameBits(p.gps_W_m.y(), q.gps_W_m.y());
  if (p.imu_valid) {
    for (int i = 0; i < 3; ++i) {
      same = same && sameBits(p.gyro_B_radps[i], q.gyro_B_radps[i]) &&
             sameBits(p.accel_B_mps2[i], q.accel_B_mps2[i]);
    }
  }
  return same;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string source = "measurements.csv";
  ft::MeasurementLog log;
  try {
    log = ft::parseMeasurementLog(ft::fuzz::text(data, size), source);
  } catch (const ft::MeasurementLogError& e) {
    ft::fuzz::expectNamed(e.what(), source + ":");
    return 0;
  } catch (...) {
    ft::fuzz::broken("measurement log: not a MeasurementLogError",
                     ft::fuzz::unexpected(std::current_exception()));
  }
  for (std::size_t i = 1; i < log.samples.size(); ++i) {
    if (!(log.samples[i].y.t_s > log.samples[i - 1].y.t_s)) {
      ft::fuzz::broken("time stamps that do not increase", std::to_string(i));
    }
  }
  for (const ft::LogSample& s : log.samples) {
    if (!std::isfinite(s.y.t_s) || !std::isfinite(s.y.delta_rad) || !std::isfinite(s.y.u1_mps) ||
        !std::isfinite(s.y.u2_radps) || (s.y.gps_valid && !s.y.gps_W_m.allFinite())) {
      ft::fuzz::broken("a non-finite value in a valid reading", std::to_string(s.line));
    }
  }

  // The writer's text of what was read reads back to the same samples.
  std::string again = ft::measurementLogHeader(log.has_imu);
  for (const ft::LogSample& s : log.samples) {
    again += ft::measurementLogRow(s.y, s.command, log.has_imu);
  }
  ft::MeasurementLog replayed;
  try {
    replayed = ft::parseMeasurementLog(again, source);
  } catch (...) {
    ft::fuzz::broken("the writer's text of a log does not read back",
                     ft::fuzz::unexpected(std::current_exception()));
  }
  if (replayed.samples.size() != log.samples.size()) {
    ft::fuzz::broken("the writer's text reads back another number of samples");
  }
  for (std::size_t i = 0; i < log.samples.size(); ++i) {
    if (!sameSample(log.samples[i], replayed.samples[i])) {
      ft::fuzz::broken("the writer's text reads back another sample",
                       "line " + std::to_string(log.samples[i].line));
    }
  }
  return 0;
}
