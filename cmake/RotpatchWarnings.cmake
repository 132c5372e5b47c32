# Warning flags for the project's own targets (third-party headers are SYSTEM).
# -Wno-maybe-uninitialized: GCC 12 reports a false positive inside OpenMesh's property
# containers (OpenMesh/Core/Utils/Property.hh:120, through std::vector's allocator) in every
# translation unit that builds a mesh; the other -Wall -Wextra warnings stay on.
function(rotpatch_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-maybe-uninitialized)
endfunction()
