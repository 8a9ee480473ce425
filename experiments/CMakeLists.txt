add_library(ft_experiments
  batch.cc
  batch_plan.cc
  batch_progress.cc
  batch_summary.cc
  bench.cc
  bootstrap.cc
  budget.cc
  components.cc
  metrics.cc
  plugin.cc
  process_pool.cc
  report.cc
  run.cc
  run_directory.cc
  scenario.cc
  scenario_keys.cc
  tune.cc
  vary_spec.cc
  video.cc
)
target_link_libraries(ft_experiments PUBLIC ft_estimator ft_controller ft_render ft_video
                      PkgConfig::YAMLCPP
                      nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

add_dependencies(ft_experiments ft_version)

add_executable(fieldtrack main.cc)
target_link_libraries(fieldtrack PRIVATE ft_experiments CLI11::CLI11)
# Plug-ins resolve the fieldtrack symbols they use against the executable that loads them.
set_target_properties(fieldtrack PROPERTIES ENABLE_EXPORTS ON)
