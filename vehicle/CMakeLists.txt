add_library(ft_vehicle
  kinematic_model.cc
  kinematic_plant.cc
  actuators.cc
  bullet_tractor.cc
  gps_sensor.cc
  sensor_suite.cc
  tire_soil.cc
  wheel.cc
)
target_link_libraries(ft_vehicle PUBLIC ft_engine ft_terrain)
