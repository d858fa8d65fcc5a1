# fieldcal_warnings(target): the project's warning set, applied per target so that
# third-party headers (included as SYSTEM) stay quiet.
function(fieldcal_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
      -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast
      $<$<COMPILE_LANGUAGE:C>:-Wno-old-style-cast>)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # GCC 12 reports false positives for std::optional of Eigen fixed-size types
      # (the optional's disengaged storage); the flow analysis is known to be wrong here.
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
    if(FIELDCAL_WARNINGS_AS_ERRORS)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
endfunction()
