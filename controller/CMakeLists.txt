add_library(ft_controller
  controller_registry.cc
  implement_lift.cc
  loop_supervisor.cc
  lqr_controller.cc
  nmpc.cc
  nmpc_controller.cc
  path_tracker.cc
  reference.cc
  reference_registry.cc
  speed_loop_compensator.cc
)
target_link_libraries(ft_controller PUBLIC ft_vehicle)
