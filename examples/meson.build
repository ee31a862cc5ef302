example_static = executable('gentrack-example-static', 'static_arena.c',
  dependencies : gentrack_dep)
if get_option('tests').allowed()
  test('example-static-arena', example_static, suite : 'examples')
endif
