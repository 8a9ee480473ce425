add_library(ft_vehicle
  kinematic_model.cc
  kinematic_plant.cc
  actuation.cc
  actuators.cc
  bullet_chassis.cc
  bullet_tractor.cc
  driveline.cc
  front_axle_pivot.cc
  gps_sensor.cc
  imu_sensor.cc
  implement.cc
  plant_registry.cc
  sensor_suite.cc
  tire_contact.cc
  tire_soil.cc
  tractor_geometry.cc
  wheel.cc
)
target_link_libraries(ft_vehicle PUBLIC ft_engine ft_terrain)
# The chassis' free step repeats the sums of Bullet's world step in Bullet's own inline vector
# code; contracted into fused multiply-adds (the native flavour) they would round otherwise than
# the library, which is built without them, so this file is compiled without contraction.
set_source_files_properties(bullet_chassis.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
