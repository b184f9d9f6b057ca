gr_test(test_video SOURCES test_video.c LIBS gr_video PkgConfig::GR_AVFORMAT PkgConfig::GR_AVCODEC
        PkgConfig::GR_AVUTIL PkgConfig::GR_SWSCALE)
# The loader's failures (src/video/libav.h) through its internal entry point.
target_include_directories(test_video PRIVATE ${PROJECT_SOURCE_DIR}/src/video)
# Where the tests write their videos (and keep one for a look by eye).
target_compile_definitions(test_video PRIVATE GR_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
