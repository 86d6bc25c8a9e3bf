# sonarsimd: renderer, sonar model, daemon.
find_package(PkgConfig REQUIRED)
find_package(OpenSceneGraph REQUIRED COMPONENTS osgViewer osgDB osgUtil)
find_package(OpenThreads REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(sdformat12 REQUIRED)
# Debian ships OpenCV's CMake config only in the heavy libopencv-dev
# metapackage (VTK, Qt, ...); the two module packages suffice. PNG files
# are libpng's (output/png_writer.cpp), not imgcodecs', which links GDAL.
find_path(OpenCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc)
  find_library(OpenCV_${module}_LIBRARY opencv_${module} REQUIRED)
  list(APPEND OpenCV_LIBS ${OpenCV_${module}_LIBRARY})
endforeach()
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)  # standalone Asio, header-only

# Every device head's codec: one folder each under src/heads/.
file(GLOB SONARSIM_HEAD_SOURCES CONFIGURE_DEPENDS src/heads/*/*.cpp)
# Every sonar kind: one folder each under src/sonar/, registered in sonar_kinds.cpp.
file(GLOB SONARSIM_SONAR_KIND_SOURCES CONFIGURE_DEPENDS src/sonar/*/*.cpp)
# Every kind of head the daemon serves, and their one registration (head_kinds.cpp).
file(GLOB SONARSIM_HEAD_KIND_SOURCES CONFIGURE_DEPENDS src/daemon/head_kinds/*.cpp)
# Unit tests sit beside what they test (foo_test.cpp by foo.cpp); the top
# CMakeLists builds them into sonarsim_unit_tests.
list(FILTER SONARSIM_HEAD_SOURCES EXCLUDE REGEX "_test\\.cpp$")
list(FILTER SONARSIM_SONAR_KIND_SOURCES EXCLUDE REGEX "_test\\.cpp$")
list(FILTER SONARSIM_HEAD_KIND_SOURCES EXCLUDE REGEX "_test\\.cpp$")

# Everything but the GL context. It calls GL functions, but links no GL
# library: each executable brings its own (libOpenGL for EGL, or libOSMesa,
# which must come first in symbol resolution).
add_library(sonarsim_core STATIC
  src/gl/context_info.cpp
  src/render/headless_graphics_context.cpp
  src/render/shader_program.cpp
  src/render/gbuffer_renderer.cpp
  src/scene/resource_resolver.cpp
  src/scene/shapes.cpp
  src/scene/mesh_loader.cpp
  src/scene/mesh_tiling.cpp
  src/scene/subdivision.cpp
  src/scene/scene_stats.cpp
  src/scene/sdf_world.cpp
  src/parallel/ordered_stage.cpp
  src/parallel/worker_pool.cpp
  src/sonar/fls_config.cpp
  src/sonar/view_plan.cpp
  src/sonar/beam_lut.cpp
  src/sonar/range_binner.cpp
  src/sonar/forward_looking_sonar.cpp
  src/sonar/sonar_spec.cpp
  src/sonar/fls_pipeline.cpp
  src/sonar/refraction.cpp
  src/sonar/multipath.cpp
  src/sonar/sea_surface_echo.cpp
  src/sonar/field_table.cpp
  src/sonar/sonar_kind.cpp
  src/sonar/sonar_kinds.cpp
  ${SONARSIM_SONAR_KIND_SOURCES}
  src/sonar/presets.cpp
  src/sonar/sample_encoding.cpp
  src/sonar/bottom_detector.cpp
  src/sonar/first_returns.cpp
  src/acoustics/absorption.cpp
  src/acoustics/sound_speed.cpp
  src/acoustics/sound_speed_profile.cpp
  src/acoustics/eigenrays.cpp
  src/acoustics/image_source.cpp
  src/acoustics/surface_backscatter.cpp
  src/acoustics/beam_pattern.cpp
  src/acoustics/propagation.cpp
  src/acoustics/speckle.cpp
  src/acoustics/acoustic_config.cpp
  src/acoustics/echo_model.cpp
  src/acoustics/material.cpp
  src/output/npy_writer.cpp
  src/output/scene_export.cpp
  src/output/png_writer.cpp
  src/output/fan_image.cpp
  src/daemon/install_paths.cpp
  src/daemon/run_config.cpp
  src/daemon/cli.cpp
  src/daemon/render_thread.cpp
  src/daemon/session.cpp
  src/daemon/head_session.cpp
  src/daemon/head_kind.cpp
  src/daemon/config_fields.cpp
  ${SONARSIM_HEAD_KIND_SOURCES}
  src/daemon/status_beacon.cpp
  src/daemon/discovery_responder.cpp
  src/daemon/server.cpp
  ${SONARSIM_HEAD_SOURCES}
  src/native/native_codec.cpp
  src/io/endpoint.cpp
  src/io/channel_driver.cpp
  src/io/listeners.cpp
)
target_include_directories(sonarsim_core PUBLIC src ${OPENSCENEGRAPH_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIR} ${ASIO_INCLUDE_DIR})
target_compile_definitions(sonarsim_core PUBLIC ASIO_STANDALONE ASIO_NO_DEPRECATED)
target_compile_definitions(sonarsim_core PUBLIC
  SONARSIM_SOURCE_DIR="${SONARSIM_ROOT}" SONARSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(sonarsim_core PUBLIC
  ${OPENSCENEGRAPH_LIBRARIES} ${OPENTHREADS_LIBRARIES}
  sdformat12::sdformat12 ${OpenCV_LIBS} PNG::PNG yaml-cpp nlohmann_json::nlohmann_json Threads::Threads
  sonarsim_protocol)
target_link_libraries(sonarsim_core PUBLIC CLI11::CLI11)

# The context libraries are object files, not archives: the core calls
# gl::createContext (the render thread), so an executable must hold the
# context's object whether or not its own code names it.
add_library(sonarsim_egl OBJECT src/gl/egl_context.cpp)
target_link_libraries(sonarsim_egl PUBLIC sonarsim_core OpenGL::EGL OpenGL::OpenGL)

add_library(sonarsim_osmesa OBJECT src/gl/osmesa_context.cpp)
target_link_libraries(sonarsim_osmesa PUBLIC PkgConfig::OSMESA sonarsim_core)

add_executable(sonarsimd src/daemon/main.cpp)
target_link_libraries(sonarsimd PRIVATE sonarsim_egl)

add_executable(sonarsimd-osmesa src/daemon/main.cpp)
target_link_libraries(sonarsimd-osmesa PRIVATE sonarsim_osmesa)
set_target_properties(sonarsimd-osmesa PROPERTIES ENABLE_EXPORTS ON)

add_executable(sonarsim-bench bench/bench_fls.cpp)
target_link_libraries(sonarsim-bench PRIVATE sonarsim_egl)
# The closed forms the refraction sweep shares with the tests.
target_include_directories(sonarsim-bench PRIVATE ${SONARSIM_ROOT}/tests/support)

add_executable(sonarsim-bench-tcp bench/bench_tcp.cpp)
target_link_libraries(sonarsim-bench-tcp PRIVATE sonarsim_client CLI11::CLI11 nlohmann_json::nlohmann_json)

install(TARGETS sonarsimd sonarsimd-osmesa RUNTIME DESTINATION bin)
install(DIRECTORY ${SONARSIM_ROOT}/shaders/ DESTINATION share/sonarsim/shaders)
install(DIRECTORY ${SONARSIM_ROOT}/scenes/ DESTINATION share/sonarsim/scenes)
