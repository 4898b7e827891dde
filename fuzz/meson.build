# libFuzzer targets (configure with CC=clang -Dfuzz=true -Db_sanitize=address); run them with
# fuzz/run.sh.  The library itself is instrumented through -fsanitize=fuzzer-no-link (top level).
foreach target : ['hdf5', 'toml']
  executable('fuzz_' + target, 'fuzz_' + target + '.c',
    dependencies: [wear_dep, hdf5_dep],
    include_directories: include_directories('../libwear/src'),
    c_args: ['-fsanitize=fuzzer'],
    link_args: ['-fsanitize=fuzzer'])
endforeach
