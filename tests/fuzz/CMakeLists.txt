# libFuzzer targets (clang only). Configure with scripts/fuzz.sh.
foreach(target hull scenario table)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE ihi::ihi)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr)
endforeach()
