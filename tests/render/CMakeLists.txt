# Tests of render/. zlib comes with libcairo2-dev (through libpng-dev); the PDF test inflates
# Cairo's content streams with it to count the path operators of a series.
find_package(ZLIB REQUIRED)
ft_add_test(csv_table_test SOURCES csv_table_test.cc LIBS ft_render)
ft_add_test(plot_test USES_STD_REGEX SOURCES plot_test.cc LIBS ft_render ZLIB::ZLIB)
ft_add_test(figures_test SOURCES figures_test.cc LIBS ft_render)
ft_add_test(batch_figures_test SOURCES batch_figures_test.cc LIBS ft_render)
# The 3-D scene and the video (render/ft_video).
ft_add_test(gl_scene_test SOURCES gl_scene_test.cc LIBS ft_video ${OPENCV_imgproc_LIBRARY})
ft_add_test(gl_linking_test SOURCES gl_linking_test.cc LIBS ft_video)
ft_add_test(run_track_test SOURCES run_track_test.cc LIBS ft_video)
ft_add_test(yuv420_test SOURCES yuv420_test.cc LIBS ft_video)
ft_add_test(video_test SOURCES video_test.cc LIBS ft_video PkgConfig::LIBAV
            ${OPENCV_videoio_LIBRARY})
if(FIELDTRACK_BUILD_BENCHMARKS)
  # The video path at 1280x720 (scene alone, overlay, encoding, the whole path); not in CTest.
  # libswscale only to time the conversion render/yuv420.h replaces.
  find_package(benchmark REQUIRED)
  pkg_check_modules(SWSCALE REQUIRED IMPORTED_TARGET libswscale)
  add_executable(video_bench video_bench.cc)
  target_link_libraries(video_bench PRIVATE ft_video benchmark::benchmark PkgConfig::LIBAV
                        PkgConfig::SWSCALE)
  target_include_directories(video_bench PRIVATE ${PROJECT_SOURCE_DIR})
endif()
