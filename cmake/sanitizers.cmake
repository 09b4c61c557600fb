# GRASP_SANITIZE=address|thread|undefined instruments every target of the build.
# "address" also enables UndefinedBehaviorSanitizer (and LeakSanitizer, part of ASan on Linux).
if(GRASP_SANITIZE STREQUAL "address")
  set(_grasp_san "-fsanitize=address,undefined" "-fno-sanitize-recover=undefined")
elseif(GRASP_SANITIZE STREQUAL "thread")
  set(_grasp_san "-fsanitize=thread")
elseif(GRASP_SANITIZE STREQUAL "undefined")
  set(_grasp_san "-fsanitize=undefined" "-fno-sanitize-recover=undefined")
elseif(NOT GRASP_SANITIZE STREQUAL "")
  message(FATAL_ERROR "GRASP_SANITIZE must be address, thread, undefined or empty, not '${GRASP_SANITIZE}'")
endif()
if(_grasp_san)
  add_compile_options(${_grasp_san} -fno-omit-frame-pointer -g)
  add_link_options(${_grasp_san})
  # C programs (examples, C ABI clients) load libgrasp's C++ code, whose UBSan checks need the
  # C++ part of the runtime; clang links it only into C++ links unless asked.
  if(CMAKE_C_COMPILER_ID STREQUAL "Clang" AND NOT GRASP_SANITIZE STREQUAL "thread")
    add_link_options($<$<LINK_LANGUAGE:C>:-fsanitize-link-c++-runtime> $<$<LINK_LANGUAGE:C>:-lstdc++>)
  endif()
endif()


# GRASP_BUILD_FUZZERS: every target gets libFuzzer's coverage instrumentation
# (-fsanitize=fuzzer-no-link), so the fuzzers in tests/fuzz are guided by the library's and the
# drivers' code too; only the fuzz executables link libFuzzer itself (-fsanitize=fuzzer).
if(GRASP_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRASP_BUILD_FUZZERS needs clang: configure with -DCMAKE_C_COMPILER=clang "
                        "-DCMAKE_CXX_COMPILER=clang++ (Debian: apt-get install clang libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Shared objects are linked with --no-undefined (a driver or libgrasp that misses a symbol fails
# at build time, not at dlopen). Clang links the sanitizer runtimes into executables only, and
# shared objects resolve them from the executable at load time: then --no-undefined cannot hold.
set(GRASP_NO_UNDEFINED "LINKER:--no-undefined")
if((_grasp_san OR GRASP_BUILD_FUZZERS) AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(GRASP_NO_UNDEFINED "")
endif()
