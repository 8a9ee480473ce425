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
  implement.cc
  sensor_suite.cc
  tire_contact.cc
  tire_soil.cc
  tractor_geometry.cc
  wheel.cc
)
target_link_libraries(ft_vehicle PUBLIC ft_engine ft_terrain)
