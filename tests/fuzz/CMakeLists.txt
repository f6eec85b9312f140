# Only in the `fuzz` preset (clang, NOMO_FUZZ=ON).
add_executable(nomo-fuzz-protocol protocol_fuzzer.cc)
target_link_libraries(nomo-fuzz-protocol PRIVATE nomo::simserver_client)
target_compile_options(nomo-fuzz-protocol PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(nomo-fuzz-protocol PRIVATE -fsanitize=fuzzer,address,undefined)
