find_package(GTest REQUIRED)
include(GoogleTest)

set(HEDCUT_TEST_DATA_DEFS
  HEDCUT_CLIPS_DIR="${PROJECT_SOURCE_DIR}/clips"
  HEDCUT_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  HEDCUT_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out"
  # The held-out photos (scripts/fetch-heldout.sh puts them there) and their list.
  HEDCUT_HELDOUT_DIR="${CMAKE_BINARY_DIR}/coherence/pkg/x/usr/share/doc/opencv-doc/examples/data"
  HEDCUT_HELDOUT_LIST="${CMAKE_CURRENT_SOURCE_DIR}/heldout-photos.txt")

# Unit tests: no GL needed.
add_executable(hedcut-unit-tests
  unit/test_grid_math.cpp unit/test_mba.cpp unit/test_image_io.cpp unit/test_metrics.cpp unit/test_vector.cpp
  unit/test_tiles.cpp unit/test_options.cpp unit/test_sequence_name.cpp unit/test_segments.cpp)
target_link_libraries(hedcut-unit-tests PRIVATE hedcut_internal OpenCVModules::imgcodecs GTest::gtest_main)
target_compile_definitions(hedcut-unit-tests PRIVATE ${HEDCUT_TEST_DATA_DEFS})
gtest_discover_tests(hedcut-unit-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fast)

# GPU tests: need an EGL context; each reports SKIP (exit 77) when none can be made.
add_executable(hedcut-gpu-tests gpu/gpu_main.cpp gpu/test_stripes.cpp gpu/test_jfa.cpp gpu/test_tone.cpp
  gpu/test_pipeline.cpp gpu/test_quality.cpp gpu/test_temporal.cpp gpu/test_video_job.cpp gpu/test_svg.cpp
  gpu/test_flow.cpp gpu/test_tiles.cpp gpu/test_carry.cpp gpu/test_still_job.cpp gpu/test_separable.cpp)
target_link_libraries(hedcut-gpu-tests PRIVATE hedcut_internal OpenCVModules::imgcodecs GTest::gtest)
target_compile_definitions(hedcut-gpu-tests PRIVATE ${HEDCUT_TEST_DATA_DEFS})
# Each suite is a CTest test of its own (a mistyped name selects nothing, which fails:
# gpu_main.cpp); GpuSuitesListed fails when the binary has a suite this list lacks. A
# suite with a test skipped (rsvg-convert missing) is reported skipped, not passed.
set(HEDCUT_GPU_SUITES GpuStripes GpuJfa GpuTone GpuPipeline GpuProgram GpuGolden GpuQuality GpuTemporal VideoJob GpuSvg
    GpuTiles GpuFlow GpuCarry StillJob GpuSeparable)
foreach(suite ${HEDCUT_GPU_SUITES})
  add_test(NAME ${suite} COMMAND hedcut-gpu-tests --gtest_filter=${suite}.*)
  set_tests_properties(${suite} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS gpu
                       SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endforeach()
add_test(NAME GpuSuitesListed COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gpu/check_suites.sh $<TARGET_FILE:hedcut-gpu-tests>
         ${HEDCUT_GPU_SUITES})
set_tests_properties(GpuSuitesListed PROPERTIES LABELS fast TIMEOUT 60)

# The command line: bad input and options give one clear line and the right exit code.
add_test(NAME CliErrors COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_errors.sh $<TARGET_FILE:hedcut>
         ${PROJECT_SOURCE_DIR}/clips ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
set_tests_properties(CliErrors PROPERTIES LABELS "fast" TIMEOUT 300)
add_test(NAME OptionTable COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_option_table.sh $<TARGET_FILE:hedcut>
         ${PROJECT_SOURCE_DIR}/clips ${CMAKE_CURRENT_BINARY_DIR}/option-table ${PROJECT_SOURCE_DIR})
set_tests_properties(OptionTable PROPERTIES LABELS "fast" TIMEOUT 300)
add_test(NAME Manual COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_manual.sh $<TARGET_FILE:hedcut>
         $<TARGET_FILE:hedcut-preview> $<TARGET_FILE:hedcut-quality> ${CMAKE_CURRENT_BINARY_DIR}/manual-out)
set_tests_properties(Manual PROPERTIES LABELS "fast" TIMEOUT 300)
add_test(NAME Subcommands COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_subcommands.sh $<TARGET_FILE:hedcut>
         ${PROJECT_SOURCE_DIR}/clips ${CMAKE_CURRENT_BINARY_DIR}/subcommands-out)
set_tests_properties(Subcommands PROPERTIES LABELS fast TIMEOUT 300)
add_test(NAME CliRun COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_run.sh $<TARGET_FILE:hedcut>
         ${PROJECT_SOURCE_DIR}/clips ${CMAKE_CURRENT_BINARY_DIR}/cli-run)
set_tests_properties(CliRun PROPERTIES LABELS "gpu" SKIP_RETURN_CODE 77 TIMEOUT 600)

# The installed package: install into a temporary prefix, build examples/convert
# against it, run it. Exit 77 without a GPU.
add_test(NAME InstalledPackage COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${PROJECT_BINARY_DIR}
         ${PROJECT_SOURCE_DIR} $<TARGET_FILE:hedcut> ${CMAKE_CURRENT_BINARY_DIR}/install-out)
set_tests_properties(InstalledPackage PROPERTIES LABELS "slow" SKIP_RETURN_CODE 77 TIMEOUT 300)

# hedcut-preview under an Xvfb server the test starts: its screenshot against the CLI's
# output. Exit 77 without Xvfb or a GL context for a window.
add_test(NAME Preview COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/preview/test_preview.sh $<TARGET_FILE:hedcut-preview>
         $<TARGET_FILE:hedcut> ${PROJECT_SOURCE_DIR}/clips ${CMAKE_CURRENT_BINARY_DIR}/preview-out)
set_tests_properties(Preview PROPERTIES LABELS "gpu" SKIP_RETURN_CODE 77 TIMEOUT 300)

# `import hedcut` from the build tree, by the python3 the module is built for. Exit 77
# without a GPU. A sanitized module needs its runtimes loaded before python3's own code.
if(TARGET hedcut_python)
  add_test(NAME Python COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_hedcut.py
           $<TARGET_FILE_DIR:hedcut_python> ${PROJECT_SOURCE_DIR}/clips $<TARGET_FILE:hedcut>
           ${CMAKE_CURRENT_BINARY_DIR}/python-out)
  set_tests_properties(Python PROPERTIES LABELS "gpu" SKIP_RETURN_CODE 77 TIMEOUT 300)
  if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE HEDCUT_ASAN_LIB
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE HEDCUT_UBSAN_LIB
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    set_tests_properties(Python PROPERTIES ENVIRONMENT "LD_PRELOAD=${HEDCUT_ASAN_LIB}:${HEDCUT_UBSAN_LIB}")
    # The install test imports the installed module too (its own commands are not preloaded).
    set_tests_properties(InstalledPackage PROPERTIES ENVIRONMENT "HEDCUT_PYTHON_PRELOAD=${HEDCUT_ASAN_LIB}:${HEDCUT_UBSAN_LIB}")
  endif()
endif()

# Makes clips with known motion for the video tests.
add_executable(hedcut-make-clip tools/make_clip.cpp)
target_link_libraries(hedcut-make-clip PRIVATE hedcut_video OpenCVModules::imgcodecs CLI11::CLI11 nlohmann_json::nlohmann_json)
add_executable(hedcut-probe tools/probe.cpp)
target_link_libraries(hedcut-probe PRIVATE hedcut_video)

# Video end to end through the CLI: round trips, audio, bad input, interruption, image
# sequences, odd sizes, segments, goldens of the bundled clip. Exit 77 without a GPU.
add_test(NAME VideoCli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/video/test_video_cli.sh $<TARGET_FILE:hedcut>
         $<TARGET_FILE:hedcut-make-clip> $<TARGET_FILE:hedcut-probe> ${PROJECT_SOURCE_DIR}/clips
         ${CMAKE_CURRENT_SOURCE_DIR}/golden ${CMAKE_CURRENT_BINARY_DIR}/video-out)
set_tests_properties(VideoCli PROPERTIES LABELS "video;slow" SKIP_RETURN_CODE 77 TIMEOUT 600)

# The run always ends, cleanly: write errors, missing folders, FIFOs, size changes,
# signals, stale temporaries, odd sizes. Exit 77 without a GPU.
add_test(NAME VideoReliability COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/video/test_reliability.sh $<TARGET_FILE:hedcut>
         $<TARGET_FILE:hedcut-make-clip> $<TARGET_FILE:hedcut-probe> ${PROJECT_SOURCE_DIR}/clips
         ${CMAKE_CURRENT_BINARY_DIR}/reliability-out)
set_tests_properties(VideoReliability PROPERTIES LABELS "video;slow" SKIP_RETURN_CODE 77 TIMEOUT 600)

# A clip cut into segments, converted apart and joined (hedcut plan, run-segment, join).
# Exit 77 without a GPU.
add_test(NAME Segments COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/segments/test_segments.sh $<TARGET_FILE:hedcut>
         $<TARGET_FILE:hedcut-make-clip> $<TARGET_FILE:hedcut-probe> ${PROJECT_SOURCE_DIR}/clips
         ${CMAKE_CURRENT_BINARY_DIR}/segments-out)
set_tests_properties(Segments PROPERTIES LABELS "video;slow" SKIP_RETURN_CODE 77 TIMEOUT 600)

# The same on a real Slurm: a single-node cluster started by the test (as root), the job
# array, a failed task named by join and rerun. Exit 77 without Slurm, munge, root or a GPU.
add_test(NAME SegmentsSlurm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/segments/test_slurm.sh $<TARGET_FILE:hedcut>
         $<TARGET_FILE:hedcut-make-clip> $<TARGET_FILE:hedcut-probe> ${PROJECT_SOURCE_DIR}/clips
         ${CMAKE_CURRENT_BINARY_DIR}/slurm-out)
set_tests_properties(SegmentsSlurm PROPERTIES LABELS "video;slow" SKIP_RETURN_CODE 77 TIMEOUT 900)

# The fuzzers' seed corpus and every input a fuzzing run found (fuzz/regressions/), run
# once through each harness built as a plain program (docs/fuzzing.md).
if(NOT HEDCUT_FUZZ)
  foreach(h image video options manifest subcommands)
    file(GLOB inputs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/corpus/${h}/* ${PROJECT_SOURCE_DIR}/fuzz/regressions/${h}/*)
    add_test(NAME FuzzRegressions.${h} COMMAND hedcut-fuzz-${h} ${inputs})
    set_tests_properties(FuzzRegressions.${h} PROPERTIES LABELS fast TIMEOUT 120)
  endforeach()
endif()
