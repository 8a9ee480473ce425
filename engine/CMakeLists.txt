add_library(ft_engine
  csv_reader.cc
  file_io.cc
  measurement_log.cc
  ocp/qp_kkt.cc
  ocp/qp_solver.cc
  ocp/dispatched_kernels.cc
  random.cc
  scenario_key.cc
  simulator.cc
)
target_include_directories(ft_engine PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${FIELDTRACK_INSTALL_INCLUDEDIR}>)
target_link_libraries(ft_engine PUBLIC PkgConfig::EIGEN3 nlohmann_json::nlohmann_json)

# What a plug-in compiles against: the headers and Eigen, no library. The fieldtrack executable
# that loads a plug-in exports the symbols it uses (experiments/plugin.h).
add_library(ft_plugin INTERFACE)
target_include_directories(ft_plugin INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${FIELDTRACK_INSTALL_INCLUDEDIR}>)
target_link_libraries(ft_plugin INTERFACE PkgConfig::EIGEN3)
target_compile_features(ft_plugin INTERFACE cxx_std_17)
