# libFuzzer targets (clang): CXX=clang++ CC=clang meson setup build-fuzz -Dfuzzing=true
# -Db_sanitize=address,undefined -Db_lundef=false; then build-fuzz/fuzz/fuzz-roi -max_total_time=60.
fuzz_args = ['-fsanitize=fuzzer']
executable('fuzz-roi', 'fuzz_roi.cpp', '../gst/roi_parse.cpp',
  include_directories : include_directories('../gst'),
  dependencies : [opencv_dep, dependency('glib-2.0')],
  cpp_args : fuzz_args, link_args : fuzz_args)
executable('fuzz-trackers', 'fuzz_trackers.cpp',
  dependencies : [core_dep], cpp_args : fuzz_args, link_args : fuzz_args)
