# Project warning flags, applied per target with grasp_target_warnings(<target>).
function(grasp_target_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>
    $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic>)
  if(GRASP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
