pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(ft_render
  batch_figures.cc
  budget_figure.cc
  csv_table.cc
  figures.cc
  plot.cc
  run_data.cc
)
target_include_directories(ft_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ft_render PUBLIC ft_engine PkgConfig::CAIRO PRIVATE nlohmann_json::nlohmann_json)

# The 3-D scene and the video (docs/design.md, section 12), a library of its own so that the figures
# need no GL. Linking: OSMesa directly (pkg-config osmesa); libEGL is dlopen'ed at run time
# (gl_context.h says why), so neither libGL nor libOpenGL is ever linked; of OpenCV only core
# (cv::Mat; the tests also use imgproc and videoio: Debian's per-module -dev packages ship no
# CMake or pkg-config files, hence find_library); FFmpeg's libavcodec (libx264), libavformat and
# libavutil for the encoder (render/video_encoder.h).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET GLOBAL libavcodec libavformat libavutil)
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc videoio)
  find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
endforeach()
add_library(ft_video
  field_scene.cc
  gl_api.cc
  gl_context.cc
  gl_context_egl.cc
  gl_context_osmesa.cc
  run_track.cc
  terrain_mesh.cc
  tractor_model.cc
  video.cc
  video_encoder.cc
  video_overlay.cc
  yuv420.cc
)
target_include_directories(ft_video PUBLIC ${PROJECT_SOURCE_DIR} ${OPENCV_INCLUDE_DIR})
target_link_libraries(ft_video PUBLIC ft_render ft_terrain ${OPENCV_core_LIBRARY}
                      PRIVATE PkgConfig::OSMESA PkgConfig::LIBAV ${CMAKE_DL_LIBS})
