# Tests of experiments/.
ft_add_test(scenario_test SOURCES scenario_test.cc LIBS ft_experiments)
ft_add_test(metrics_test SOURCES metrics_test.cc LIBS ft_experiments)
ft_add_test(bench_pair_test SOURCES bench_pair_test.cc LIBS ft_experiments)
ft_add_test(closed_loop_kinematic_test SOURCES closed_loop_kinematic_test.cc LIBS ft_experiments
            LABELS accuracy)
ft_add_test(cli_test SOURCES cli_test.cc LIBS ft_experiments nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE FIELDTRACK_EXE="$<TARGET_FILE:fieldtrack>")
add_dependencies(cli_test fieldtrack)
ft_add_test(cli_limits_test SOURCES cli_limits_test.cc batch_test_support.cc
            LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(cli_limits_test PRIVATE FIELDTRACK_EXE="$<TARGET_FILE:fieldtrack>")
add_dependencies(cli_limits_test fieldtrack)
ft_add_test(vary_spec_test SOURCES vary_spec_test.cc LIBS ft_experiments)
ft_add_test(batch_plan_test SOURCES batch_plan_test.cc LIBS ft_experiments)
ft_add_test(bootstrap_test SOURCES bootstrap_test.cc LIBS ft_experiments)
ft_add_test(batch_summary_test SOURCES batch_summary_test.cc LIBS ft_experiments)
ft_add_test(directory_lock_test SOURCES directory_lock_test.cc LIBS ft_experiments)
ft_add_test(batch_test SOURCES batch_test.cc batch_test_support.cc
            LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(batch_test PRIVATE FIELDTRACK_EXE="$<TARGET_FILE:fieldtrack>")
add_dependencies(batch_test fieldtrack)
ft_add_test(batch_slurm_test USES_STD_REGEX SOURCES batch_slurm_test.cc batch_test_support.cc
            LIBS nlohmann_json::nlohmann_json LABELS slurm)
target_compile_definitions(batch_slurm_test PRIVATE FIELDTRACK_EXE="$<TARGET_FILE:fieldtrack>"
                           HOLD_PLUGIN="$<TARGET_FILE:test_hold_plugin>"
                           FIELDTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(batch_slurm_test fieldtrack test_hold_plugin)
ft_add_test(closed_loop_mhe_test SOURCES closed_loop_mhe_test.cc LIBS ft_experiments
            LABELS accuracy)
ft_add_test(closed_loop_bullet_test SOURCES closed_loop_bullet_test.cc LIBS ft_experiments
            LABELS accuracy)
ft_add_test(closed_loop_fieldtrack_test SOURCES closed_loop_fieldtrack_test.cc LIBS ft_experiments
            LABELS accuracy)
ft_add_test(loop_allocation_test SOURCES loop_allocation_test.cc LIBS ft_experiments)
ft_add_test(samples_csv_test SOURCES samples_csv_test.cc LIBS ft_experiments)

# Run-time plug-ins (experiments/plugin.h): one that loads, one built against another version, one
# that is no plug-in.
add_library(test_hold_plugin MODULE plugins/hold_plugin.cc)
target_link_libraries(test_hold_plugin PRIVATE ft_plugin)
add_library(test_old_plugin MODULE plugins/hold_plugin.cc)
target_link_libraries(test_old_plugin PRIVATE ft_plugin)
target_compile_definitions(test_old_plugin PRIVATE FIELDTRACK_PLUGIN_BUILT_AGAINST="0.0.1-test")
add_library(test_not_a_plugin MODULE plugins/not_a_plugin.cc)
add_library(test_bad_key_plugin MODULE plugins/bad_key_plugin.cc)
target_link_libraries(test_bad_key_plugin PRIVATE ft_plugin)
ft_add_test(plugin_test SOURCES plugin_test.cc batch_test_support.cc
            LIBS ft_experiments nlohmann_json::nlohmann_json)
target_compile_definitions(plugin_test PRIVATE
  FIELDTRACK_EXE="$<TARGET_FILE:fieldtrack>"
  HOLD_PLUGIN="$<TARGET_FILE:test_hold_plugin>"
  OLD_PLUGIN="$<TARGET_FILE:test_old_plugin>"
  NOT_A_PLUGIN="$<TARGET_FILE:test_not_a_plugin>"
  BAD_KEY_PLUGIN="$<TARGET_FILE:test_bad_key_plugin>")
# The test loads the plug-in into itself too, so it exports the symbols a plug-in uses.
set_target_properties(plugin_test PROPERTIES ENABLE_EXPORTS ON)
add_dependencies(plugin_test fieldtrack test_hold_plugin test_old_plugin test_not_a_plugin
                 test_bad_key_plugin)
ft_add_test(registry_test SOURCES registry_test.cc LIBS ft_experiments)
ft_add_test(tune_test SOURCES tune_test.cc LIBS ft_experiments)
ft_add_test(outputs_doc_test USES_STD_REGEX SOURCES outputs_doc_test.cc LIBS ft_experiments)
target_compile_definitions(outputs_doc_test PRIVATE FIELDTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ft_add_test(replay_test SOURCES replay_test.cc batch_test_support.cc LIBS ft_experiments nlohmann_json::nlohmann_json)
target_compile_definitions(replay_test PRIVATE FIELDTRACK_EXE="$<TARGET_FILE:fieldtrack>")
add_dependencies(replay_test fieldtrack)
ft_add_test(health_test SOURCES health_test.cc LIBS ft_experiments)
ft_add_test(fault_profile_test SOURCES fault_profile_test.cc LIBS ft_experiments)
# The fault campaign's CI slice: 50 faulted runs, 15 s on two cores (190 s under the sanitizers).
ft_add_test(fault_campaign_test COST 1000 SOURCES fault_campaign_test.cc batch_test_support.cc
            LIBS nlohmann_json::nlohmann_json LABELS faults)
target_compile_definitions(fault_campaign_test PRIVATE FIELDTRACK_EXE="$<TARGET_FILE:fieldtrack>")
add_dependencies(fault_campaign_test fieldtrack)
ft_add_test(budget_test SOURCES budget_test.cc batch_test_support.cc
            LIBS ft_experiments nlohmann_json::nlohmann_json)
target_compile_definitions(budget_test PRIVATE FIELDTRACK_EXE="$<TARGET_FILE:fieldtrack>")
add_dependencies(budget_test fieldtrack)
