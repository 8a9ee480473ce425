#include "experiments/components.h"

#include "controller/controller_registry.h"
#include "controller/implement_lift.h"
#include "controller/reference_registry.h"
#include "controller/speed_loop_compensator.h"
#include "estimator/estimator_registry.h"
#include "estimator/measurement_guard.h"
#include "terrain/terrain.h"
#include "vehicle/plant_registry.h"

namespace ft {
namespace {

PlantContext plantContext(const Scenario& sc, const Reference& reference) {
  PlantContext ctx;
  const Eigen::Vector3d start = reference.startPose(sc.getDouble("start.lateral_offset_m"),
                                                    sc.getRadians("start.heading_error_deg"));
  ctx.x0 = StateVec(start(0), start(1), start(2), 0.0);
  ctx.seed = static_cast<std::uint64_t>(sc.getInt("seed"));
  ctx.reference_min_m = Eigen::Vector2d(1e300, 1e300);
  ctx.reference_max_m = Eigen::Vector2d(-1e300, -1e300);
  for (const ReferencePoint& p : reference.points()) {
    ctx.reference_min_m = ctx.reference_min_m.cwiseMin(Eigen::Vector2d(p.x_m, p.y_m));
    ctx.reference_max_m = ctx.reference_max_m.cwiseMax(Eigen::Vector2d(p.x_m, p.y_m));
  }
  return ctx;
}

}  // namespace

TerrainOptions fieldTerrainOptions(const Scenario& sc, const Reference& reference) {
  const PlantContext ctx = plantContext(sc, reference);
  return terrainOptionsFrom(sc, ctx.reference_min_m, ctx.reference_max_m);
}

LoopComponents::LoopComponents(const Scenario& sc)
    : reference(referenceFrom(sc)),
      model(sc.getDouble("vehicle.wheelbase_m"), sc.getDouble("sensors.gps.antenna_offset_m")),
      plant_name(sc.getString("plant")),
      estimator_name(sc.getString("estimator")),
      controller_name(sc.getString("controller")) {
  const bool fixed_params = sc.getBool("nmpc.fixed_params");
  plant = plantRegistry().get(plant_name, "plant").make(sc, plantContext(sc, reference));
  estimator = std::make_unique<MeasurementGuard>(
      estimatorRegistry()
          .get(estimator_name, "estimator")
          .make(sc, EstimatorContext{model, *plant, fixed_params}),
      gpsGateOptionsFrom(sc));
  controller = controllerRegistry()
                   .get(controller_name, "controller")
                   .make(sc, ControllerContext{model, reference, fixed_params});
  if (sc.getDouble("speed_loop.gain") > 0.0 || sc.getDouble("speed_loop.integral_gain_1ps") > 0.0) {
    SpeedLoopCompensatorOptions o;
    o.gain = sc.getDouble("speed_loop.gain");
    o.integral_gain_1ps = sc.getDouble("speed_loop.integral_gain_1ps");
    o.max_mps = sc.getDouble("speed_loop.max_mps");
    o.sample_period_s = sc.getDouble("sample.period_s");
    o.speed_min_mps = sc.getDouble("nmpc.speed_min_mps");
    o.speed_max_mps = sc.getDouble("nmpc.speed_max_mps");
    controller = std::make_unique<SpeedLoopCompensator>(std::move(controller), o);
  }
  if (sc.getBool("implement.raise_in_headlands")) {
    controller = std::make_unique<ImplementLift>(std::move(controller), reference);
  }
}

}  // namespace ft
