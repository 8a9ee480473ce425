add_library(ft_experiments
  batch.cc
  batch_plan.cc
  batch_progress.cc
  batch_summary.cc
  bench.cc
  bench_pair.cc
  bootstrap.cc
  budget.cc
  components.cc
  directory_lock.cc
  fault_campaign.cc
  fault_profile.cc
  health.cc
  metrics.cc
  plugin.cc
  process_pool.cc
  replay.cc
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

# The command line as a library (cliMain), for the executable and the Python module.
add_library(ft_cli main.cc)
target_link_libraries(ft_cli PUBLIC ft_experiments PRIVATE CLI11::CLI11)

add_executable(fieldtrack fieldtrack_main.cc)
target_link_libraries(fieldtrack PRIVATE ft_cli)
# Plug-ins resolve the fieldtrack symbols they use against the executable that loads them.
set_target_properties(fieldtrack PROPERTIES ENABLE_EXPORTS ON)
