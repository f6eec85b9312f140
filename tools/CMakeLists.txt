# Executables (layer 4). Binary names are part of the interface.
find_package(CLI11 REQUIRED)

nomo_add_executable(nomo-sim SOURCES nomo-sim/main.cc DEPS nomo::simserver CLI11::CLI11)
target_compile_definitions(nomo-sim PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
