# Tests of estimator/.
ft_add_test(arrival_cost_test SOURCES arrival_cost_test.cc LIBS ft_estimator)
ft_add_test(mhe_test SOURCES mhe_test.cc estimator_test_util.cc LIBS ft_estimator)
ft_add_test(estimator_accuracy_test SOURCES estimator_accuracy_test.cc estimator_test_util.cc
            LIBS ft_estimator)

# The Ipopt oracle for the MHE's nonlinear program (tests only).
pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)
if(IPOPT_FOUND)
  ft_add_test(mhe_oracle_test SOURCES mhe_oracle_test.cc estimator_test_util.cc
              LIBS ft_estimator PkgConfig::IPOPT)
endif()

if(FIELDTRACK_BUILD_BENCHMARKS)
  # Google Benchmark of the MHE's two phases; not registered with CTest.
  find_package(benchmark REQUIRED)
  add_executable(mhe_bench mhe_bench.cc estimator_test_util.cc)
  target_link_libraries(mhe_bench PRIVATE ft_estimator benchmark::benchmark)
  target_include_directories(mhe_bench PRIVATE ${PROJECT_SOURCE_DIR})
endif()
ft_add_test(terrain_compensation_test SOURCES terrain_compensation_test.cc LIBS ft_estimator)
ft_add_test(gyro_heading_test SOURCES gyro_heading_test.cc LIBS ft_estimator)
ft_add_test(measurement_guard_test SOURCES measurement_guard_test.cc LIBS ft_estimator)
