cmake_minimum_required(VERSION 3.22)
project(hedcut VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HEDCUT_BUILD_TESTS "Build the test suite" ON)
option(HEDCUT_BUILD_BENCH "Build the benchmark" ON)
option(HEDCUT_PYTHON "Build the Python module (import hedcut; pybind11)" ON)
# The Python module is a shared object that links the static libraries below.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_package(OpenCVModules REQUIRED)   # cmake/FindOpenCVModules.cmake
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(glm REQUIRED)             # GLSL-shaped vectors for the host-side mirrors of the shaders
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

# Our own code builds clean with these on.
set(HEDCUT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# --- shaders: validated offline, then embedded (cmake/EmbedShaders.cmake) ---------------
file(GLOB HEDCUT_SHADER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.comp)
file(GLOB HEDCUT_SHADER_INCLUDES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.glsl)
set(HEDCUT_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${HEDCUT_SHADER_CPP}
  COMMAND ${CMAKE_COMMAND}
          -DSHADER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/shaders
          -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/generated
          -DVALIDATOR=${GLSLANG_VALIDATOR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  DEPENDS ${HEDCUT_SHADER_SOURCES} ${HEDCUT_SHADER_INCLUDES}
          ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  COMMENT "Validating and embedding GLSL shaders"
  VERBATIM)

# --- files: image headers and decoding, temporary names renamed into place (used by
# both layers below, and by the fuzzers on their own) ---
# Stills are decoded and encoded by libav's image codecs, which the video layer links
# anyway: OpenCV's imgcodecs pulls in GDAL and some 130 libraries whose initialisers cost
# every run a tenth of a second (docs/benchmarks.md, start-up).
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libswscale libswresample libavutil)
# libavformat's headers only: video/avformat_lazy.cpp loads the library at its first use,
# so that a still does not pay for loading it and what it links at every start.
pkg_check_modules(LIBAVFORMAT REQUIRED libavformat)
add_library(hedcut_io STATIC src/io/temp_name.cpp src/io/image_io.cpp src/io/sequence_name.cpp video/av.cpp)
target_include_directories(hedcut_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(hedcut_io SYSTEM PUBLIC ${LIBAVFORMAT_INCLUDE_DIRS})
target_link_libraries(hedcut_io PUBLIC OpenCVModules::OpenCV PRIVATE PkgConfig::LIBAV)
target_compile_options(hedcut_io PRIVATE ${HEDCUT_WARNINGS})

# --- video/: the libav layer, frames in and frames out, knowing nothing of stylization ---
add_library(hedcut_video STATIC video/reader.cpp video/writer.cpp video/audio_convert.cpp video/segment_media.cpp
            video/avformat_lazy.cpp)
target_include_directories(hedcut_video PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(hedcut_video PUBLIC PkgConfig::LIBAV OpenCVModules::OpenCV hedcut_io ${CMAKE_DL_LIBS})
target_compile_options(hedcut_video PRIVATE ${HEDCUT_WARNINGS})

# --- the library: one static library a folder, each in its own namespace -------------
# include/hedcut/ is the public API (installed); src/ the parts inside, for this build's
# programs and tests only. The public headers use OpenCV's Mat and nothing else: the GL
# loader, EGL, JSON and GLM are the library's own business (a static library's private
# dependencies still reach the link line, as $<LINK_ONLY:...>).
function(hedcut_part target)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                             $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
  target_compile_options(${target} PRIVATE ${HEDCUT_WARNINGS})
endfunction()
# src/core (hedcut::core): the parameters and their validation, the paper's formulas, the MBA.
add_library(hedcut_core STATIC src/core/grid_math.cpp src/core/mba.cpp src/core/levels.cpp src/core/params.cpp)
hedcut_part(hedcut_core)
target_link_libraries(hedcut_core PUBLIC OpenCVModules::OpenCV PRIVATE $<BUILD_INTERFACE:glm::glm>)
target_compile_definitions(hedcut_core PUBLIC HEDCUT_VERSION="${PROJECT_VERSION}")
# src/gpu (hedcut::gpu): the EGL context, GL RAII, programs and the embedded shaders.
add_library(hedcut_gpu STATIC src/gpu/context.cpp src/gpu/program_pool.cpp src/gpu/gl.cpp src/gpu/shaders.cpp
            ${HEDCUT_SHADER_CPP})
hedcut_part(hedcut_gpu)
target_link_libraries(hedcut_gpu PUBLIC OpenCVModules::OpenCV PRIVATE PkgConfig::EPOXY PkgConfig::EGL $<BUILD_INTERFACE:glm::glm>
                      ${CMAKE_DL_LIBS})
# src/pipeline (hedcut, hedcut::detail): the paper's passes as stages of one Pipeline.
add_library(hedcut_pipeline STATIC
  src/pipeline/pipeline.cpp src/pipeline/tiled.cpp src/pipeline/pass_util.cpp src/pipeline/tone_stage.cpp
  src/pipeline/carry_stage.cpp src/pipeline/line_stage.cpp src/pipeline/field_stage.cpp src/pipeline/grid_stage.cpp
  src/pipeline/warm_stage.cpp src/pipeline/render_stage.cpp src/pipeline/mosaic_stage.cpp src/pipeline/debug_views.cpp
  src/pipeline/stripe_source.cpp)
hedcut_part(hedcut_pipeline)
target_link_libraries(hedcut_pipeline PUBLIC hedcut_core hedcut_gpu hedcut_io
                      PRIVATE PkgConfig::EPOXY nlohmann_json::nlohmann_json $<BUILD_INTERFACE:glm::glm>)
# src/motion (hedcut::motion): the optical flows, on the CPU (OpenCV's DIS, contrib's
# families for the yardstick) and on the GPU.
add_library(hedcut_motion STATIC src/motion/motion.cpp src/motion/contrib_flow.cpp src/motion/gpu_flow.cpp
            src/motion/gpu_motion.cpp)
hedcut_part(hedcut_motion)
target_link_libraries(hedcut_motion PUBLIC hedcut_gpu PRIVATE PkgConfig::EPOXY $<BUILD_INTERFACE:glm::glm> ${CMAKE_DL_LIBS})
# Where an install puts libhedcut-optflow.so, relative to the prefix (motion/contrib_flow.cpp).
include(GNUInstallDirs)
set_source_files_properties(src/motion/contrib_flow.cpp PROPERTIES
                            COMPILE_DEFINITIONS HEDCUT_MODULE_DIR="${CMAKE_INSTALL_LIBDIR}/hedcut")
# src/metrics (hedcut::metrics): the quality and coherence figures.
add_library(hedcut_metrics STATIC src/metrics/dot_motion.cpp src/metrics/quality.cpp src/metrics/temporal_metrics.cpp)
hedcut_part(hedcut_metrics)
target_link_libraries(hedcut_metrics PUBLIC hedcut_motion hedcut_core)
# src/api (hedcut): the public Stylizer, exported as hedcut::hedcut, which brings the parts.
add_library(hedcut_api STATIC src/api/stylizer.cpp)
hedcut_part(hedcut_api)
target_link_libraries(hedcut_api PUBLIC hedcut_pipeline hedcut_metrics hedcut_motion hedcut_gpu hedcut_core hedcut_io)

# --- the shader variants the pipeline really compiles (its generated defines and the
# unrolled stripe match in place), for several spacings, validated at build time: the
# embedding step above checks each file in its default form only. ---
add_executable(hedcut-shader-variants src/tools/shader_variants.cpp)
target_link_libraries(hedcut-shader-variants PRIVATE hedcut_api PkgConfig::EPOXY glm::glm)
target_compile_options(hedcut-shader-variants PRIVATE ${HEDCUT_WARNINGS})
set(HEDCUT_VARIANTS_STAMP ${CMAKE_CURRENT_BINARY_DIR}/generated/variants.validated)
add_custom_command(
  OUTPUT ${HEDCUT_VARIANTS_STAMP}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_CURRENT_BINARY_DIR}/generated/variants
  COMMAND hedcut-shader-variants ${CMAKE_CURRENT_BINARY_DIR}/generated/variants
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_BINARY_DIR}/generated/variants -DVALIDATOR=${GLSLANG_VALIDATOR}
          -DSTAMP=${HEDCUT_VARIANTS_STAMP} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ValidateShaders.cmake
  DEPENDS hedcut-shader-variants ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ValidateShaders.cmake
  COMMENT "Validating the shader variants the pipeline compiles"
  VERBATIM)
add_custom_target(shader-variants ALL DEPENDS ${HEDCUT_VARIANTS_STAMP})

# --- job/: the video frame loop (decode, flow, GPU, encode on three threads), on both ---
find_package(Threads REQUIRED)
add_library(hedcut_job STATIC src/job/video_job.cpp src/job/thread_cpu.cpp)
target_link_libraries(hedcut_job PUBLIC hedcut_api
                      PRIVATE hedcut_video PkgConfig::EPOXY $<BUILD_INTERFACE:glm::glm> Threads::Threads)
target_compile_options(hedcut_job PRIVATE ${HEDCUT_WARNINGS})

# --- vector/: the hedcut as shapes (SVG, PDF through cairo), pen-plotter order; for this
# build's programs, not installed (the library's API is rasters) ---
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-pdf)
add_library(hedcut_vector STATIC src/vector/svg.cpp src/vector/draw.cpp src/vector/plot.cpp src/vector/centreline.cpp)
target_link_libraries(hedcut_vector PUBLIC hedcut_api PRIVATE PkgConfig::CAIRO)
target_compile_options(hedcut_vector PRIVATE ${HEDCUT_WARNINGS})

# --- still/: the still conversion as a job (output size, tiles, raster and vector output),
# for this build's programs, beside vector/ (not installed: the library's API for stills is
# include/hedcut/stylizer.h) ---
add_library(hedcut_still STATIC src/still/still_job.cpp src/still/heap_room.cpp)
target_link_libraries(hedcut_still PUBLIC hedcut_api hedcut_vector PRIVATE PkgConfig::EPOXY $<BUILD_INTERFACE:glm::glm>)
target_compile_options(hedcut_still PRIVATE ${HEDCUT_WARNINGS})

# --- segments/: a long clip over many machines (plan, manifest, one segment's job, join),
# for this build's programs (docs/segments.md) ---
add_library(hedcut_segments STATIC src/segments/segments.cpp)
target_link_libraries(hedcut_segments PUBLIC hedcut_job PRIVATE hedcut_video nlohmann_json::nlohmann_json)
target_compile_options(hedcut_segments PRIVATE ${HEDCUT_WARNINGS})

# This build's own programs and tests reach inside (src/, video/): they get what the
# internal headers include. Not installed.
add_library(hedcut_internal INTERFACE)
target_link_libraries(hedcut_internal INTERFACE hedcut_still hedcut_vector hedcut_segments hedcut_job hedcut_video PkgConfig::EPOXY PkgConfig::EGL
                      nlohmann_json::nlohmann_json glm::glm)
# The named looks (--preset newspaper): presets/, installed into share/hedcut/presets; a
# program run from this build finds them in the source tree.
target_compile_definitions(hedcut_internal INTERFACE HEDCUT_SOURCE_PRESETS="${CMAKE_CURRENT_SOURCE_DIR}/presets")
install(DIRECTORY presets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hedcut/presets FILES_MATCHING PATTERN "*.json")

# --- the installed package: find_package(hedcut) gives hedcut::hedcut (stills,
# include/hedcut/stylizer.h) and hedcut::job (clips, include/hedcut/video.h); also a
# pkg-config file. Static libraries, so the config finds their dependencies again. Each
# part is exported by its folder's and namespace's name (src/job, hedcut::job: the frame
# loop; video/, hedcut::video: the libav layer). ---
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(hedcut_api PROPERTIES EXPORT_NAME hedcut)
set_target_properties(hedcut_core PROPERTIES EXPORT_NAME core)
set_target_properties(hedcut_gpu PROPERTIES EXPORT_NAME gpu)
set_target_properties(hedcut_pipeline PROPERTIES EXPORT_NAME pipeline)
set_target_properties(hedcut_motion PROPERTIES EXPORT_NAME motion)
set_target_properties(hedcut_metrics PROPERTIES EXPORT_NAME metrics)
set_target_properties(hedcut_job PROPERTIES EXPORT_NAME job)
set_target_properties(hedcut_video PROPERTIES EXPORT_NAME video)
set_target_properties(hedcut_io PROPERTIES EXPORT_NAME io)
install(TARGETS hedcut_io hedcut_core hedcut_gpu hedcut_pipeline hedcut_motion hedcut_metrics hedcut_api hedcut_video
                hedcut_job EXPORT hedcutTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/hedcut DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(HEDCUT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hedcut)
install(EXPORT hedcutTargets NAMESPACE hedcut:: DESTINATION ${HEDCUT_CMAKE_DIR})
configure_package_config_file(cmake/hedcutConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/hedcutConfig.cmake
                              INSTALL_DESTINATION ${HEDCUT_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hedcutConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hedcutConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/hedcutConfigVersion.cmake
              cmake/FindOpenCVModules.cmake DESTINATION ${HEDCUT_CMAKE_DIR})
configure_file(cmake/hedcut.pc.in ${CMAKE_CURRENT_BINARY_DIR}/hedcut.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hedcut.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# --- the yardstick's flows of another family (DeepFlow, TV-L1) from OpenCV's contrib
# optflow module, as a module that `hedcut metrics` loads at first use
# (src/yardstick/optflow_module.cpp says why); built where that module is installed. ---
find_library(HEDCUT_OPTFLOW_LIBRARY opencv_optflow)
find_path(HEDCUT_OPTFLOW_INCLUDE opencv2/optflow.hpp PATH_SUFFIXES opencv4)
if(HEDCUT_OPTFLOW_LIBRARY AND HEDCUT_OPTFLOW_INCLUDE)
  add_library(hedcut-optflow MODULE src/yardstick/optflow_module.cpp)
  set_target_properties(hedcut-optflow PROPERTIES PREFIX lib OUTPUT_NAME hedcut-optflow
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  target_include_directories(hedcut-optflow SYSTEM PRIVATE ${HEDCUT_OPTFLOW_INCLUDE})
  target_link_libraries(hedcut-optflow PRIVATE ${HEDCUT_OPTFLOW_LIBRARY} OpenCVModules::OpenCV)
  target_compile_options(hedcut-optflow PRIVATE ${HEDCUT_WARNINGS})
  install(TARGETS hedcut-optflow LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/hedcut)
else()
  message(STATUS "OpenCV's contrib optflow module not found: hedcut metrics --flow deepflow and tvl1 are unavailable")
endif()

# The program's parts beside main.cpp: the console, the jobs, the subcommands (src/app/ is
# no library; the manifest and subcommand fuzzers build them in as well).
set(HEDCUT_APP_SOURCES src/app/console.cpp src/app/convert.cpp src/app/subcommands.cpp src/app/segments.cpp)
add_executable(hedcut src/app/main.cpp ${HEDCUT_APP_SOURCES})
target_link_libraries(hedcut PRIVATE hedcut_internal CLI11::CLI11 Threads::Threads)
target_compile_options(hedcut PRIVATE ${HEDCUT_WARNINGS})

add_executable(hedcut-quality src/app/quality_main.cpp)
target_link_libraries(hedcut-quality PRIVATE hedcut_internal CLI11::CLI11)
target_compile_options(hedcut-quality PRIVATE ${HEDCUT_WARNINGS})

# hedcut-preview: a GLFW window on the same library (src/preview).
find_package(glfw3 REQUIRED)
add_executable(hedcut-preview src/preview/preview_main.cpp)
target_link_libraries(hedcut-preview PRIVATE hedcut_internal glfw CLI11::CLI11)
target_compile_options(hedcut-preview PRIVATE ${HEDCUT_WARNINGS})
install(TARGETS hedcut hedcut-quality hedcut-preview RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Each program's manual page and bash completion, made by the program from its option
# table once it is built (--help-man, --bash-completion; src/app/manual.h), so that
# neither is written by hand beside --help.
set(HEDCUT_MANUALS)
foreach(prog hedcut hedcut-preview hedcut-quality)
  set(page ${CMAKE_CURRENT_BINARY_DIR}/man/${prog}.1)
  set(completion ${CMAKE_CURRENT_BINARY_DIR}/completions/${prog})
  add_custom_command(OUTPUT ${page} ${completion}
                     COMMAND ${CMAKE_COMMAND} -E make_directory man completions
                     COMMAND sh -c "\"$1\" --help-man > \"$2\" && \"$1\" --bash-completion > \"$3\"" sh
                             $<TARGET_FILE:${prog}> ${page} ${completion}
                     DEPENDS ${prog} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     COMMENT "Making ${prog}'s manual page and bash completion" VERBATIM)
  list(APPEND HEDCUT_MANUALS ${page} ${completion})
  install(FILES ${page} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  install(FILES ${completion} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
endforeach()
add_custom_target(hedcut-manuals ALL DEPENDS ${HEDCUT_MANUALS})

# --- python/: `import hedcut` (pybind11), the library and the option table for Python
# (docs/python.md). Built for the system's python3 (Debian's, where pybind11-dev and
# python3-numpy are), not a python3 that comes first on PATH from elsewhere, and installed
# where that python3 finds it under the prefix. ---
if(HEDCUT_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the python3 the module is built for")
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(hedcut_python MODULE src/python/module.cpp)
  set_target_properties(hedcut_python PROPERTIES OUTPUT_NAME hedcut LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python)
  target_link_libraries(hedcut_python PRIVATE hedcut_internal CLI11::CLI11 Threads::Threads)
  target_compile_options(hedcut_python PRIVATE ${HEDCUT_WARNINGS})
  # Debian's python3 reads /usr/lib/python3/dist-packages and, under any other prefix,
  # PREFIX/lib/python3.X/dist-packages (/usr/local's is on its path).
  if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
    set(HEDCUT_PYTHON_DIR_DEFAULT lib/python3/dist-packages)
  else()
    set(HEDCUT_PYTHON_DIR_DEFAULT lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
  endif()
  set(HEDCUT_PYTHON_DIR ${HEDCUT_PYTHON_DIR_DEFAULT} CACHE STRING "where the Python module is installed, under the prefix")
  install(TARGETS hedcut_python LIBRARY DESTINATION ${HEDCUT_PYTHON_DIR})
endif()

# --- fuzzing (docs/fuzzing.md): libFuzzer harnesses for the image-header path, the video
# reader, option parsing, the segments' manifest and the subcommands' options. With HEDCUT_FUZZ (clang, usually with ASan and UBSan in
# CMAKE_CXX_FLAGS and -fsanitize=fuzzer-no-link for coverage) they are fuzzers; without,
# each is a plain program that runs the seed corpus and the kept regression inputs once,
# in the test suite (FuzzRegressions). ---
option(HEDCUT_FUZZ "build the libFuzzer harnesses (needs clang)" OFF)
set(HEDCUT_FUZZ_TARGETS)
foreach(h image video options manifest subcommands)
  add_executable(hedcut-fuzz-${h} fuzz/fuzz_${h}.cpp)
  if(HEDCUT_FUZZ)
    target_compile_options(hedcut-fuzz-${h} PRIVATE -fsanitize=fuzzer)
    target_link_options(hedcut-fuzz-${h} PRIVATE -fsanitize=fuzzer)
  else()
    target_compile_definitions(hedcut-fuzz-${h} PRIVATE HEDCUT_FUZZ_STANDALONE)
  endif()
  list(APPEND HEDCUT_FUZZ_TARGETS hedcut-fuzz-${h})
endforeach()
target_link_libraries(hedcut-fuzz-image PRIVATE hedcut_io)
target_link_libraries(hedcut-fuzz-video PRIVATE hedcut_video)
target_link_libraries(hedcut-fuzz-options PRIVATE hedcut_api hedcut_io hedcut_video CLI11::CLI11)
target_compile_definitions(hedcut-fuzz-options PRIVATE HEDCUT_VERSION="${PROJECT_VERSION}")
target_link_libraries(hedcut-fuzz-manifest PRIVATE hedcut_segments)
# The subcommands' options: the program's own sources (src/app/ is no library).
target_sources(hedcut-fuzz-subcommands PRIVATE ${HEDCUT_APP_SOURCES})
target_link_libraries(hedcut-fuzz-subcommands PRIVATE hedcut_internal CLI11::CLI11 Threads::Threads)
add_custom_target(fuzzers DEPENDS ${HEDCUT_FUZZ_TARGETS})

if(HEDCUT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HEDCUT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(hedcut-bench bench/bench_pipeline.cpp)
  target_link_libraries(hedcut-bench PRIVATE hedcut_internal OpenCVModules::imgcodecs benchmark::benchmark)
  target_compile_options(hedcut-bench PRIVATE ${HEDCUT_WARNINGS})
  target_compile_definitions(hedcut-bench PRIVATE HEDCUT_CLIPS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/clips")
  add_executable(hedcut-flow-bench bench/bench_flow.cpp)
  target_link_libraries(hedcut-flow-bench PRIVATE hedcut_internal)
  target_compile_options(hedcut-flow-bench PRIVATE ${HEDCUT_WARNINGS})
  add_executable(hedcut-vector-bench bench/bench_vector.cpp)
  target_link_libraries(hedcut-vector-bench PRIVATE hedcut_internal OpenCVModules::imgcodecs)
  target_compile_options(hedcut-vector-bench PRIVATE ${HEDCUT_WARNINGS})
  target_compile_definitions(hedcut-vector-bench PRIVATE HEDCUT_CLIPS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/clips")
endif()
