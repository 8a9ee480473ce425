add_library(ft_engine
  csv_reader.cc
  file_io.cc
  ocp/qp_kkt.cc
  ocp/qp_solver.cc
  random.cc
  simulator.cc
)
target_include_directories(ft_engine PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(ft_engine PUBLIC PkgConfig::EIGEN3 nlohmann_json::nlohmann_json)
