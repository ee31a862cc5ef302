# libFuzzer harnesses (-Dfuzz=enabled; clang only). docs/security.md says
# what they decode and check and how to run them.
#
#   CC=clang CXX=clang++ meson setup /tmp/fz -Dfuzz=enabled -Dbuildtype=debug
#   ninja -C /tmp/fz tests/fuzz/fuzz_tracker tests/fuzz/fuzz_parsers
#
# The library and the parsers are compiled again here with coverage
# instrumentation (-fsanitize=fuzzer-no-link) and ASan + UBSan, so libFuzzer
# sees their branches and the sanitizers their accesses; the normal build's
# libraries are left as they are. A debug build keeps the arena guards on,
# so gentrack_check() also sees writes between the arena's sub-objects.
fuzz_opt = get_option('fuzz')
if fuzz_opt.disabled()
  subdir_done()
endif

fuzz_cc = meson.get_compiler('c')
# -O1 whatever the buildtype: at -O0 an execution is several times slower
fuzz_flags = ['-fsanitize=fuzzer-no-link,address,undefined', '-fno-sanitize-recover=all',
  '-fno-omit-frame-pointer', '-O1', '-g']
# The library is compiled without comparison tracing (trace-cmp; the
# harnesses keep it): its integer comparisons are loop bounds, indices and
# counts over values the harness decoded itself, where they are traced, and
# a saved image the harness damages fails its checksum first. Tracing them
# took over half of every execution.
fuzz_lib_flags = fuzz_flags + ['-fno-sanitize-coverage=trace-cmp',
  '-fsanitize-coverage-ignorelist=' + (meson.current_source_dir() / 'coverage_ignore.txt')]
fuzz_link = ['-fsanitize=fuzzer,address,undefined']
fuzz_ok = fuzz_cc.get_id() == 'clang' and fuzz_cc.links(
  'int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n) { (void)d; (void)n; return 0; }',
  args : fuzz_link, name : 'libFuzzer (-fsanitize=fuzzer)')
if not fuzz_ok
  if fuzz_opt.enabled()
    error('-Dfuzz=enabled needs clang with libFuzzer (CC=clang CXX=clang++; apt: clang libclang-rt-14-dev)')
  endif
  message('fuzz harnesses need clang with libFuzzer; skipping them')
  subdir_done()
endif

gentrack_fuzz_lib = static_library('gentrack_fuzz', gentrack_sources,
  include_directories : inc,
  c_args : gentrack_c_args + fuzz_lib_flags,
  dependencies : m_dep,
  install : false)

fuzz_tracker = executable('fuzz_tracker', 'fuzz_tracker.c',
  include_directories : inc,
  link_with : gentrack_fuzz_lib,
  dependencies : m_dep,
  c_args : fuzz_flags,
  link_args : fuzz_link,
  install : false)
# The same harness on a few operations and one run (no determinism replay):
# many more executions a second, for breadth (docs/security.md).
fuzz_tracker_quick = executable('fuzz_tracker_quick', 'fuzz_tracker.c',
  include_directories : inc,
  link_with : gentrack_fuzz_lib,
  dependencies : m_dep,
  c_args : fuzz_flags + ['-DFUZZ_MAX_OPS=8u', '-DFUZZ_ONE_RUN=1'],
  link_args : fuzz_link,
  install : false)

# The parsers: tools/mot_io.cpp (det.txt, seqinfo.ini through inih) and
# tools/config_file.cpp; no OpenCV.
if not add_languages('cpp', required : fuzz_opt, native : false)
  subdir_done()
endif
fuzz_cxx = meson.get_compiler('cpp')
if fuzz_cxx.get_id() != 'clang'
  if fuzz_opt.enabled()
    error('-Dfuzz=enabled needs clang++ as the C++ compiler too (CXX=clang++)')
  endif
  subdir_done()
endif
fuzz_inih = dependency('inih', required : fuzz_opt)
if not fuzz_inih.found()
  message('fuzz_parsers needs inih (apt: libinih-dev); skipping it')
  subdir_done()
endif
fuzz_tools_dir = meson.project_source_root() / 'tools'
fuzz_parsers = executable('fuzz_parsers', 'fuzz_parsers.cpp',
  fuzz_tools_dir / 'mot_io.cpp', fuzz_tools_dir / 'config_file.cpp',
  include_directories : [inc, include_directories('../../tools')],
  link_with : gentrack_fuzz_lib,
  dependencies : [fuzz_inih, m_dep],
  cpp_args : fuzz_flags,
  link_args : fuzz_link,
  override_options : ['cpp_std=c++17', 'warning_level=2'],
  install : false)
