add_library(ft_estimator
  arrival_cost.cc
  course_initializer.cc
  ekf.cc
  estimator_registry.cc
  gyro_heading.cc
  measurement_guard.cc
  mhe.cc
  mhe_estimator.cc
  terrain_compensation.cc
  truth_estimator.cc
)
target_link_libraries(ft_estimator PUBLIC ft_vehicle)
