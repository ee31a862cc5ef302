# A project that uses gentrack as a Meson subproject, built by tests/run_all.sh
# to prove dependency('gentrack') and meson.override_dependency work.
project('gentrack-consumer', 'c', default_options : ['c_std=c99', 'warning_level=3', 'werror=true'])
dep = dependency('gentrack', fallback : ['gentrack', 'gentrack_dep'],
  default_options : ['tests=disabled', 'tools=disabled', 'examples=disabled'])
test('consumer', executable('consumer', 'main.c', dependencies : dep))
