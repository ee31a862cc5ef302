gentrack_sources = files(
  'arena.c',
  'assign.c',
  'associate.c',
  'camera.c',
  'cluster.c',
  'config.c',
  'cost.c',
  'detections.c',
  'egomotion.c',
  'geometry.c',
  'grid.c',
  'groups.c',
  'prng.c',
  'pso.c',
  'sample.c',
  'scores.c',
  'snapshot.c',
  'sort.c',
  'status.c',
  'tracker.c',
  'update.c',
  'velocity.c',
)

gentrack_c_args = []
if get_option('guards').enabled()
  gentrack_c_args += '-DGENTRACK_GUARDS=1'
elif get_option('guards').disabled()
  gentrack_c_args += '-DGENTRACK_NO_GUARDS=1'
endif
# The library must not depend on a hosted environment: no heap, no stdio.
# -ffp-contract=off keeps every product rounded on its own (the same floats
# on x86-64 and ARM); -fno-math-errno and -fno-trapping-math change no value
# (the library reads neither errno nor FP exception flags) but let the
# particle loops vectorise: sqrtf becomes one instruction and a select after
# an arithmetic operation no longer has to stay a branch.
gentrack_c_args += cc.get_supported_arguments('-ffp-contract=off', '-fno-math-errno', '-fno-trapping-math')
# 32-bit x86 defaults to x87 maths, whose 80-bit intermediates round
# differently (a size-gate ratio of exactly 1.3 fails there): SSE2 gives the
# same single-precision floats as x86-64 and ARM. Pre-SSE2 CPUs are not
# supported.
if host_machine.cpu_family() == 'x86'
  gentrack_c_args += cc.get_supported_arguments('-msse2', '-mfpmath=sse')
endif
if not get_option('status_strings')
  gentrack_c_args += '-DGENTRACK_NO_STATUS_STRINGS=1'
endif
# Features firmware can leave out (src/switches.h, docs/porting.md).
foreach f : get_option('leave_out')
  gentrack_c_args += '-DGENTRACK_NO_@0@=1'.format(f.to_upper())
endforeach

# Bare-metal targets have no shared libraries (and want no -fPIC).
lib_kind = host_machine.system() == 'none' ? 'static' : get_option('default_library')
# A Windows DLL exports the API (GENTRACK_SHARED_BUILD) and its users import
# it (GENTRACK_DLL, passed on by gentrack_dep and pkg-config).
windows_dll = host_machine.system() == 'windows' and lib_kind != 'static'
if windows_dll
  gentrack_c_args += '-DGENTRACK_SHARED_BUILD=1'
endif

install_headers('../include/gentrack/gentrack.h', subdir : 'gentrack')

# The unit tests link the internal objects, which call internal functions
# directly and also hold a few functions only the tests call (scalar
# reference forms of the chunked kernels, single-cell grid setters, PCG
# helpers), compiled in with GENTRACK_TESTING. The shipped library is the same
# sources with the same flags, without them.
gentrack_internal = static_library('gentrack_internal', gentrack_sources,
  include_directories : inc,
  c_args : gentrack_c_args + ['-DGENTRACK_TESTING=1'],
  dependencies : m_dep,
  gnu_symbol_visibility : 'hidden',
  pic : host_machine.system() != 'none',
  install : false)

# The shipped library is compiled as one translation unit, and on hosted
# targets with link-time optimisation: the compiler then sees every caller of
# the internal functions, inlines the small ones one stage calls in another
# (box overlaps, grid lookups) and specialises the rest (docs/porting.md).
# Same floats either way (-ffp-contract=off holds through LTO). Fat objects
# keep the static archive linkable without LTO, or by another compiler.
# Bare metal leaves it off: on a Cortex-M7 it saves 1.3 KB of code but puts
# gentrack_step's stack at 1,020 bytes (860 without), past what the
# -fstack-usage call graph of the compiled objects says (docs/memory.md).
lib_lto = get_option('lto').disable_auto_if(host_machine.system() == 'none').allowed()
lib_overrides = ['unity=on', 'unity_size=100']
lib_c_args = gentrack_c_args
if lib_lto
  lib_overrides += 'b_lto=true'
  lib_c_args += cc.get_supported_arguments('-ffat-lto-objects')
endif

gentrack_lib = build_target('gentrack', gentrack_sources,
  target_type : lib_kind == 'both' ? 'both_libraries' : lib_kind + '_library',
  include_directories : inc,
  c_args : lib_c_args,
  dependencies : m_dep,
  gnu_symbol_visibility : 'hidden',
  pic : host_machine.system() != 'none',
  override_options : lib_overrides,
  version : meson.project_version(),
  install : true)

gentrack_dep = declare_dependency(
  link_with : gentrack_lib,
  include_directories : inc,
  compile_args : windows_dll ? ['-DGENTRACK_DLL=1'] : [],
  dependencies : m_dep)
meson.override_dependency('gentrack', gentrack_dep)

# For the unit tests: the same objects, with the internal headers visible.
gentrack_internal_dep = declare_dependency(
  link_with : gentrack_internal,
  include_directories : [inc, include_directories('.')],
  compile_args : ['-DGENTRACK_TESTING=1'],
  dependencies : m_dep)

pkg = import('pkgconfig')
pkg.generate(gentrack_lib,
  name : 'gentrack',
  description : 'GenTrack3 online multi-object tracking, no heap',
  extra_cflags : windows_dll ? ['-DGENTRACK_DLL=1'] : [],
  libraries_private : m_dep)
