# Tests of engine/.
ft_add_test(random_test SOURCES random_test.cc LIBS ft_engine)
ft_add_test(rk4_sensitivity_test SOURCES rk4_sensitivity_test.cc LIBS ft_vehicle)
ft_add_test(condensing_test SOURCES condensing_test.cc LIBS ft_vehicle)
ft_add_test(qp_solver_test SOURCES qp_solver_test.cc qp_test_problems.cc LIBS ft_engine)
ft_add_test(qp_kkt_test SOURCES qp_kkt_test.cc LIBS ft_engine)
ft_add_test(simulator_test SOURCES simulator_test.cc LIBS ft_engine)
if(FIELDTRACK_BUILD_BENCHMARKS)
  # Google Benchmark program for the QP solver's feedback phase; not registered with CTest.
  find_package(benchmark REQUIRED)
  add_executable(qp_solver_bench qp_solver_bench.cc qp_test_problems.cc)
  target_link_libraries(qp_solver_bench PRIVATE ft_engine benchmark::benchmark)
  target_include_directories(qp_solver_bench PRIVATE ${PROJECT_SOURCE_DIR})
endif()
