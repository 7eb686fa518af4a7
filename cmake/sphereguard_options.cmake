# Compiler flags shared by every sphereguard target.
add_library(sphereguard_flags INTERFACE)
target_compile_options(sphereguard_flags INTERFACE -Wall -Wextra -Wpedantic
  # GCC 12 reports -Wrestrict false positives inside std::string concatenation (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(SPHEREGUARD_SANITIZE)
  # -O1: the sanitizers' usual level; at -O0 the suite runs several times slower.
  # Line tables are all a sanitizer report needs (file:line in every frame); full debug info
  # would make the build slower and its objects several times larger.
  target_compile_options(sphereguard_flags INTERFACE -O1 -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                         $<$<CXX_COMPILER_ID:Clang>:-gline-tables-only>)
  target_link_options(sphereguard_flags INTERFACE -fsanitize=address,undefined)
endif()
if(SPHEREGUARD_FUZZ)
  # libFuzzer builds (clang): everything is sanitized; only the parsers (the io layer, see
  # src/CMakeLists.txt) and the fuzz targets get libFuzzer's coverage instrumentation, which would
  # slow every other test of the same build (a callback per comparison).
  target_compile_options(sphereguard_flags INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(sphereguard_flags INTERFACE -fsanitize=address,undefined)
endif()
