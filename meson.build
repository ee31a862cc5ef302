project('gentrack', 'c',
  version : '0.2.0',
  license : 'MIT',
  meson_version : '>= 0.63',
  default_options : [
    'c_std=c99',
    'warning_level=3',
    'werror=true',
    'buildtype=release',
    'b_ndebug=if-release',
    'default_library=both',
  ])

cc = meson.get_compiler('c')
is_cross = meson.is_cross_build()

# libm for sqrtf/expf; firmware toolchains provide it through newlib.
m_dep = cc.find_library('m', required : false)

inc = include_directories('include')

subdir('src')

if get_option('tests').allowed() or get_option('tools').allowed()
  add_languages('cpp', required : false, native : false)
endif

if get_option('examples').allowed()
  subdir('examples')
endif
if get_option('tools').allowed() and not is_cross
  subdir('tools')
endif
if get_option('tests').allowed() and not is_cross
  subdir('tests')
endif
