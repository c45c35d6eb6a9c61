# ihi_enable_warnings(target): the project's warning set, optionally as errors.
function(ihi_enable_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wnon-virtual-dtor)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wshadow=local)
    endif()
    if(IHI_WARNINGS_AS_ERRORS)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
    # Reproducible floating point across builds: no fused multiply-add contraction.
    target_compile_options(${target} PRIVATE -ffp-contract=off)
  endif()
endfunction()
