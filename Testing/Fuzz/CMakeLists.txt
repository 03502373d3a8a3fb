# libFuzzer targets (clang only; scripts/sanitize.sh builds them with INFOFUSION_FUZZ=ON in
# its ASan+UBSan build, where every object already carries -fsanitize=fuzzer-no-link).
#   FuzzCore     the core's whole fusion path on random grids, values, bins and strategies
#   FuzzHeaders  the reader's NIfTI-1 / MetaImage / NRRD header validation on raw bytes
# ctest runs each for a short smoke run (new inputs go to the build folder, never to the
# committed seed corpus Testing/Fuzz/corpus/<target>/); long runs: see scripts/sanitize.sh.
if (NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "INFOFUSION_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif ()

add_executable(FuzzCore FuzzCore.cxx)
target_link_libraries(FuzzCore PRIVATE InfoFusion::Core)

add_executable(FuzzHeaders FuzzHeaders.cxx "${PROJECT_SOURCE_DIR}/Filters/IO/MedicalImageHeader.cxx")
target_include_directories(FuzzHeaders PRIVATE "${PROJECT_SOURCE_DIR}/Filters/IO")

# Executions of each smoke run: FuzzCore runs about 12 inputs a second under ASan on one
# quiet core (two whole fusions of up to 16^3 voxels each), FuzzHeaders about 4000.
set(INFOFUSION_FUZZ_CORE_RUNS 500 CACHE STRING "Executions of FuzzCore's ctest smoke run")
set(INFOFUSION_FUZZ_HEADERS_RUNS 20000 CACHE STRING "Executions of FuzzHeaders' ctest smoke run")
set(runs_FuzzCore ${INFOFUSION_FUZZ_CORE_RUNS})
set(runs_FuzzHeaders ${INFOFUSION_FUZZ_HEADERS_RUNS})
foreach (target IN ITEMS FuzzCore FuzzHeaders)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set(work "${CMAKE_CURRENT_BINARY_DIR}/corpus-${target}")
  file(MAKE_DIRECTORY "${work}")
  add_test(NAME Fuzz.${target}.Smoke
    COMMAND ${target} -runs=${runs_${target}} -seed=1 -timeout=60 -rss_limit_mb=2048
            -max_total_time=240 "${work}" "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}")
  # libFuzzer exits non-zero on a crash, a sanitizer report, a leak or a timeout.
  set_tests_properties(Fuzz.${target}.Smoke PROPERTIES TIMEOUT 300)
endforeach ()
