# TABLECLEAR_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer on every target this
# project compiles (libraries, apps, tests, benchmarks, examples), so that the instrumented code
# and its callers agree. Included before any add_subdirectory; the flags are directory-wide.
# UBSan aborts on the first finding (-fno-sanitize-recover) so that a test fails instead of
# printing a line nobody reads; frame pointers keep ASan's stack traces whole.
# Prebuilt dependencies (PCL, OpenCV, MuJoCo, GoogleTest …) are not instrumented.
# The suite under sanitizers: scripts/sanitize.sh (docs/development.md).
if(TABLECLEAR_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "TABLECLEAR_SANITIZE needs GCC or Clang (found ${CMAKE_CXX_COMPILER_ID})")
  endif()
  set(TABLECLEAR_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
  add_compile_options(${TABLECLEAR_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
  # Eigen turns EIGEN_MALLOC_ALREADY_ALIGNED off under __SANITIZE_ADDRESS__ and then allocates
  # through its handmade aligned malloc (a pointer offset from malloc's). The prebuilt libpcl_*
  # were compiled without ASan, with plain malloc: a PCL buffer allocated in our instrumented code
  # and freed inside libpcl (ConvexHull) was then "free on address not malloc()-ed". ASan's malloc
  # is 16-byte aligned on x86-64, as glibc's is (Eigen asserts it with asserts on, as here), so
  # both sides can use plain malloc, as they do in the Release build.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# TABLECLEAR_BUILD_FUZZERS: the libFuzzer harnesses of fuzz/ (scripts/fuzz.sh, build-fuzz/).
# Every library is compiled with coverage instrumentation for libFuzzer plus ASan and UBSan
# (fuzzer-no-link: no main); the harnesses themselves link with -fsanitize=fuzzer
# (fuzz/CMakeLists.txt). Clang only: GCC has no libFuzzer.
if(TABLECLEAR_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TABLECLEAR_BUILD_FUZZERS needs Clang with libFuzzer (found "
                        "${CMAKE_CXX_COMPILER_ID}): configure with CC=clang-14 CXX=clang++-14, "
                        "or run scripts/fuzz.sh")
  endif()
  if(TABLECLEAR_SANITIZE)
    message(FATAL_ERROR "TABLECLEAR_BUILD_FUZZERS already adds ASan+UBSan: leave TABLECLEAR_SANITIZE off")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)  # why: TABLECLEAR_SANITIZE above
endif()
