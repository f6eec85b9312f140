# Helpers that give every project target the same warnings and sanitizer settings.
# Third-party targets never get these flags.

function(nomo_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  if(NOMO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(NOMO_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(NOMO_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# nomo_add_library(<folder> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates nomo_<folder> with alias nomo::<folder>; public headers in <folder>/include.
function(nomo_add_library folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target nomo_${folder})
  add_library(${target} ${ARG_SOURCES})
  add_library(nomo::${folder} ALIAS ${target})
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  nomo_target_options(${target})
endfunction()

# nomo_add_executable(<name> SOURCES ... DEPS ...)
function(nomo_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  nomo_target_options(${name})
endfunction()

# nomo_add_test(<name> SOURCES ... DEPS ...): a GoogleTest binary registered with CTest.
function(nomo_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    NOMO_SHARED_DIR="${NOMO_SHARED_DIR}" NOMO_CONFIG_DIR="${NOMO_CONFIG_DIR}"
    NOMO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  nomo_target_options(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# nomo_add_benchmark(<name> SOURCES ... DEPS ...): a Google Benchmark binary in <build>/bench/.
function(nomo_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE NOMO_SHARED_DIR="${NOMO_SHARED_DIR}" NOMO_CONFIG_DIR="${NOMO_CONFIG_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  nomo_target_options(${name})
endfunction()
