# The Cortex-M7 example for QEMU's mps2-an500 (docs/porting.md, "On a
# Cortex-M7"): its own startup code and linker script, semihosting output.
# Included by examples/meson.build in an arm-none-eabi cross build; the host
# variant of the same main.c is built there in a native build.
m7_ld = meson.current_source_dir() / 'mps2-an500.ld'
gentrack_m7 = executable('gentrack-m7', 'main.c', 'platform_m7.c', 'startup_m7.c',
  dependencies : gentrack_dep,
  c_args : cc.get_supported_arguments('-ffp-contract=off'),
  link_args : ['-nostartfiles', '-T' + m7_ld, '-Wl,--gc-sections',
               '-Wl,-Map=' + (meson.current_build_dir() / 'gentrack-m7.map')],
  link_depends : files('mps2-an500.ld'),
  name_suffix : 'elf')

# meson test runs it when QEMU is there (tests/run_all.sh also compares its
# checksums with the host's).
qemu_arm = find_program('qemu-system-arm', required : false, native : true)
if qemu_arm.found()
  test('cortex-m7-qemu', qemu_arm,
    args : ['-M', 'mps2-an500', '-nographic', '-semihosting', '-icount', 'shift=0', '-kernel', gentrack_m7],
    timeout : 300, suite : 'examples')
endif
