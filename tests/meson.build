# The libFuzzer harnesses (-Dfuzz=enabled, clang; they need no cmocka).
if get_option('fuzz').allowed()
  subdir('fuzz')
endif

cmocka_dep = dependency('cmocka', required : get_option('tests'))
if not cmocka_dep.found()
  subdir_done()
endif

# One cmocka program per module. They link the internal objects so they can
# test internal functions directly.
unit_tests = {
  'arena' : files('test_arena.c'),
  'prng' : files('test_prng.c'),
  'geometry' : files('test_geometry.c'),
  'assign' : files('test_assign.c'),
  'grid' : files('test_grid.c'),
  'config' : files('test_config.c'),
  'tracker' : files('test_tracker.c'),
  'stages' : files('test_stages.c'),
  'scenarios' : files('test_scenarios.c', 'scene.c'),
  'association' : files('test_association.c', 'scene.c'),
  'appearance' : files('test_appearance.c'),
  'camera' : files('test_camera.c'),
  'egomotion' : files('test_egomotion.c'),
  'scores' : files('test_scores.c'),
  'groups' : files('test_groups.c'),
  'snapshot' : files('test_snapshot.c', 'scene.c'),
}

test_c_args = gentrack_c_args + ['-DGENTRACK_EXPECTED_VERSION="@0@"'.format(meson.project_version())]

# What the build left out (src/switches.h), as GENTRACK_FEATURE_* bits: the
# features suite checks gentrack_features() and GENTRACK_ERR_UNSUPPORTED
# against it. The other suites exercise every feature, so a build that
# leaves some out runs the features suite alone.
feature_bits = {'appearance' : 1, 'groups' : 2, 'camera' : 4, 'global_assoc' : 8, 'camera_estimate' : 32}
left_out = get_option('status_strings') ? 0 : 16
foreach f : get_option('leave_out')
  left_out += feature_bits[f]
endforeach
# a build without camera motion has no estimate of it either
if 'camera' in get_option('leave_out') and 'camera_estimate' not in get_option('leave_out')
  left_out += 32
endif
exe = executable('test_features', 'test_features.c',
  dependencies : [gentrack_dep, cmocka_dep],
  c_args : test_c_args + ['-DGENTRACK_EXPECT_LEFT_OUT=@0@u'.format(left_out)])
test('features', exe, suite : 'unit', timeout : 300)
if get_option('leave_out').length() > 0
  subdir_done()
endif

foreach name, src : unit_tests
  exe = executable('test_' + name, src,
    dependencies : [gentrack_internal_dep, cmocka_dep],
    c_args : test_c_args)
  test(name, exe, suite : 'unit', timeout : 300)
endforeach

# The portable count-trailing-zeros of grid.c (GENTRACK_PORTABLE_CTZ, what
# compilers without __builtin_ctz get): the grid suite again with grid.c
# compiled in with the fallback forced (an object given to the linker wins
# over the archive's grid.o, which is then never pulled), and ctz32() itself
# against __builtin_ctz.
portable_ctz_args = test_c_args + ['-DGENTRACK_PORTABLE_CTZ=1']
exe = executable('test_grid_portable_ctz', 'test_grid.c', '../src/grid.c',
  dependencies : [gentrack_internal_dep, cmocka_dep],
  c_args : portable_ctz_args)
test('grid-portable-ctz', exe, suite : ['unit', 'portable'], timeout : 300)
exe = executable('test_ctz', 'test_ctz.c',
  dependencies : [gentrack_internal_dep, cmocka_dep],
  c_args : portable_ctz_args)
test('ctz', exe, suite : ['unit', 'portable'], timeout : 300)

# Two trackers in two threads, bit-identical to the same runs one after the
# other (no shared mutable state); tests/run_all.sh also runs it under
# ThreadSanitizer.
threads_dep = dependency('threads', required : false)
if threads_dep.found()
  exe = executable('test_threads', 'test_threads.c', 'scene.c',
    dependencies : [gentrack_dep, cmocka_dep, threads_dep],
    c_args : test_c_args)
  test('threads', exe, suite : 'threads', timeout : 300)
endif

# Every public header compiles on its own, as C99 and as C++.
header_c = executable('test_header_c', 'header_only.c',
  dependencies : gentrack_dep)
test('header-c99', header_c, suite : 'headers')
# (A C++ compiler that cannot link, like g++ -m32 without g++-multilib in
# the 32-bit build, skips it.)
if (add_languages('cpp', required : false, native : false) and
    meson.get_compiler('cpp').links('int main() { return 0; }', name : 'C++ programs link'))
  header_cpp = executable('test_header_cpp', 'header_only.cpp',
    dependencies : gentrack_dep, override_options : ['cpp_std=c++11'])
  test('header-c++', header_cpp, suite : 'headers')
endif

# The libraries must not reference any heap or stdio symbol (each kind this
# build makes: -Ddefault_library=static or shared makes one).
nm = find_program('nm', required : false)
if nm.found()
  if lib_kind != 'shared'
    test('symbols-static', find_program('check_symbols.sh'),
      args : [nm.full_path(), lib_kind == 'both' ? gentrack_lib.get_static_lib() : gentrack_lib],
      suite : 'symbols')
  endif
  if lib_kind != 'static'
    test('symbols-shared', find_program('check_symbols.sh'),
      args : [nm.full_path(), lib_kind == 'both' ? gentrack_lib.get_shared_lib() : gentrack_lib],
      suite : 'symbols')
  endif
endif

valgrind = find_program('valgrind', required : false)
if valgrind.found()
  add_test_setup('valgrind',
    exe_wrapper : [valgrind, '--tool=memcheck', '--leak-check=full', '--show-leak-kinds=all',
                   '--errors-for-leak-kinds=all', '--track-origins=yes', '--error-exitcode=42',
                   '--quiet'],
    timeout_multiplier : 10,
    # the symbol checks and the TrackEval wrapper test are scripts, not our code;
    # OpenCV's thread pools keep memory valgrind calls lost, so tests that run
    # OpenCV (suite opencv) are checked by the ASan build instead; the
    # portable-ctz builds (suite portable) differ from the grid suite only in
    # ctz32's arithmetic, so memcheck would see the same code again
    exclude_suites : ['symbols', 'scripts', 'opencv', 'portable'])
endif

# The tools' own tests (C++17), when the tools are built.
if is_variable('tools_common_dep')
  subdir('tools')
endif
