# Warnings are errors for the project's own code (not for generated or third-party code).
function(hbmpc_strict target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror -Wshadow
                                           -Wnon-virtual-dtor -Wno-missing-field-initializers)
endfunction()
