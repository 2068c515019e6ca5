# strider_render: draws walker episodes headless (Cairo, 2-D vector drawing)
# into PNG frames, animated GIFs (giflib) and MP4s (the ffmpeg program, piped).
# Uses env/ and common/; no sockets, no protobuf.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(GIF 5 REQUIRED)

add_library(strider_render
  episode_render.cc
  gif_writer.cc
  image.cc
  mp4_pipe.cc
  policy.cc
  scene.cc
  video_sink.cc
)
target_include_directories(strider_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_render PUBLIC strider_env strider_config PkgConfig::CAIRO GIF::GIF)
