if not meson.is_cross_build()
  example_static = executable('gentrack-example-static', 'static_arena.c',
    dependencies : gentrack_dep)
  # The Cortex-M7 example's scene and checksums on the host: tests/run_all.sh
  # compares its lines with the target's under QEMU.
  example_m7_host = executable('gentrack-example-m7-host', 'cortex-m7/main.c', 'cortex-m7/platform_host.c',
    dependencies : gentrack_dep,
    c_args : cc.get_supported_arguments('-ffp-contract=off'))
  if get_option('tests').allowed()
    test('example-static-arena', example_static, suite : 'examples')
    test('example-cortex-m7-host', example_m7_host, suite : 'examples')
  endif
elif host_machine.cpu_family() == 'arm' and host_machine.system() == 'none'
  # bare metal: static_arena.c needs stdio, the Cortex-M7 example brings its own
  subdir('cortex-m7')
endif
