test('eval', find_program('test_eval.sh'), env : ['GENTRACK_EVAL=' + meson.project_source_root() / 'tools' / 'gentrack-eval'], suite : ['tools', 'scripts'], timeout : 600)
test('hog', executable('test_hog', 'test_hog.cpp', dependencies : [tools_common_dep, cmocka_dep], override_options : ['cpp_std=c++17']), suite : ['tools', 'opencv'], timeout : 300)
test('mot-io', executable('test_mot_io', 'test_mot_io.cpp', dependencies : [tools_common_dep, cmocka_dep], override_options : ['cpp_std=c++17']), suite : 'tools')
test('config-file', executable('test_config_file', 'test_config_file.cpp', dependencies : [tools_common_dep, cmocka_dep], override_options : ['cpp_std=c++17']), suite : 'tools')
test('colour', executable('test_colour', 'test_colour.cpp', dependencies : [tools_common_dep, cmocka_dep], override_options : ['cpp_std=c++17']), suite : ['tools', 'opencv'])
test('sim', executable('test_sim', 'test_sim.cpp', dependencies : [tools_common_dep, cmocka_dep], override_options : ['cpp_std=c++17']), suite : ['tools', 'opencv'], timeout : 300)
test('e2e', find_program('test_e2e.sh'), args : [meson.project_build_root() / 'tools'], depends : [gentrack_demo, gentrack_sim], suite : ['tools', 'scripts'], timeout : 300)
test('modes-mot17', find_program('test_modes_mot17.sh'), args : [meson.project_build_root() / 'tools'], env : ['GENTRACK_EVAL=' + meson.project_source_root() / 'tools' / 'gentrack-eval'], depends : [gentrack_demo], suite : ['tools', 'scripts'], timeout : 600)
# hostile inputs to the demo; suite opencv keeps it out of valgrind and in the ASan build
test('demo-input', find_program('test_demo_input.sh'), args : [meson.project_build_root() / 'tools'], depends : [gentrack_demo, gentrack_sim], suite : ['tools', 'opencv'], timeout : 300)
# a video file as input (--input, --det, --detector hog); the video is made from a gentrack-sim scene
test('demo-video', find_program('test_demo_video.sh'), args : [meson.project_build_root() / 'tools'], depends : [gentrack_demo, gentrack_sim], suite : ['tools', 'opencv'], timeout : 300)
# camera-motion compensation: --cmc-file and --cmc on a gentrack-sim robot-moving scene, bad motion files
test('demo-cmc', find_program('test_demo_cmc.sh'), args : [meson.project_build_root() / 'tools'], env : ['GENTRACK_EVAL=' + meson.project_source_root() / 'tools' / 'gentrack-eval'], depends : [gentrack_demo, gentrack_sim], suite : ['tools', 'opencv'], timeout : 300)
test('compare', find_program('test_compare.sh'), args : [meson.project_build_root() / 'tools'], depends : [gentrack_demo, gentrack_bench], suite : ['tools', 'scripts'], timeout : 900)
test('derive', find_program('test_derive.sh'), suite : ['tools', 'scripts'])
test('bench-peers', find_program('test_bench_peers.sh'), args : [meson.project_build_root() / 'tools'], depends : [gentrack_bench, gentrack_sim], suite : ['tools', 'scripts'], timeout : 600)
