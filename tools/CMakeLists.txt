# Executables (layer 4). Binary names are part of the interface.
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

nomo_add_executable(nomo-sim SOURCES nomo-sim/main.cc DEPS nomo::simserver nomo::locomotion CLI11::CLI11)
target_compile_definitions(nomo-sim PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The gait tuner's optimiser (issue 7 builds nomo-gait-tune on it).
add_library(nomo_gait_tune STATIC gait_tune/cmaes.cc gait_tune/gait_tuner.cc gait_tune/walk_fitness.cc)
add_library(nomo::gait_tune ALIAS nomo_gait_tune)
target_include_directories(nomo_gait_tune PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nomo_gait_tune PUBLIC nomo::core nomo::locomotion PRIVATE nomo::simserver Threads::Threads)
nomo_target_options(nomo_gait_tune)

nomo_add_executable(nomo-gait-tune SOURCES nomo-gait-tune/main.cc DEPS nomo::gait_tune CLI11::CLI11)
target_compile_definitions(nomo-gait-tune PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-gait-tune PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
