# Tests of experiments/.
ft_add_test(scenario_test SOURCES scenario_test.cc LIBS ft_experiments)
ft_add_test(metrics_test SOURCES metrics_test.cc LIBS ft_experiments)
ft_add_test(closed_loop_kinematic_test SOURCES closed_loop_kinematic_test.cc LIBS ft_experiments
            LABELS accuracy)
ft_add_test(cli_test SOURCES cli_test.cc LIBS ft_experiments nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE FIELDTRACK_EXE="$<TARGET_FILE:fieldtrack>")
add_dependencies(cli_test fieldtrack)
ft_add_test(vary_spec_test SOURCES vary_spec_test.cc LIBS ft_experiments)
ft_add_test(batch_plan_test SOURCES batch_plan_test.cc LIBS ft_experiments)
ft_add_test(bootstrap_test SOURCES bootstrap_test.cc LIBS ft_experiments)
ft_add_test(batch_summary_test SOURCES batch_summary_test.cc LIBS ft_experiments)
ft_add_test(batch_test SOURCES batch_test.cc batch_test_support.cc
            LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(batch_test PRIVATE FIELDTRACK_EXE="$<TARGET_FILE:fieldtrack>")
add_dependencies(batch_test fieldtrack)
ft_add_test(batch_slurm_test SOURCES batch_slurm_test.cc batch_test_support.cc
            LIBS nlohmann_json::nlohmann_json LABELS slurm)
target_compile_definitions(batch_slurm_test PRIVATE FIELDTRACK_EXE="$<TARGET_FILE:fieldtrack>"
                           FIELDTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(batch_slurm_test fieldtrack)
ft_add_test(closed_loop_mhe_test SOURCES closed_loop_mhe_test.cc LIBS ft_experiments
            LABELS accuracy)
ft_add_test(closed_loop_bullet_test SOURCES closed_loop_bullet_test.cc LIBS ft_experiments
            LABELS accuracy)
ft_add_test(loop_allocation_test SOURCES loop_allocation_test.cc LIBS ft_experiments)
