# Programs for people: the MOTChallenge demo, the scene simulator, the
# benchmark and the TrackEval wrapper. They own all file I/O and OpenCV;
# the library never sees either.
if not add_languages('cpp', required : get_option('tools'), native : false)
  subdir_done()
endif

cxx = meson.get_compiler('cpp')
tool_cpp_args = cxx.get_supported_arguments('-Wall', '-Wextra')
opencv_dep = dependency('opencv4', required : get_option('tools'), include_type : 'system')
inih_dep = dependency('inih', required : get_option('tools'))
threads_dep = dependency('threads')

if not opencv_dep.found() or not inih_dep.found()
  message('gentrack tools need OpenCV 4 and inih (apt: libopencv-dev libinih-dev); skipping them')
  subdir_done()
endif

# Shared by the tools and their tests: MOTChallenge files, config files,
# HoG descriptors, the scene simulator, camera-motion files and estimation.
tools_common = static_library('gentrack_tools_common',
  'mot_io.cpp', 'config_file.cpp', 'hog.cpp', 'colour.cpp', 'scene_sim.cpp', 'cmc.cpp',
  dependencies : [gentrack_dep, opencv_dep, inih_dep],
  cpp_args : tool_cpp_args,
  override_options : ['cpp_std=c++17', 'warning_level=2'])
tools_common_dep = declare_dependency(link_with : tools_common,
  include_directories : include_directories('.'),
  dependencies : [gentrack_dep, opencv_dep, inih_dep])

tool_opts = ['cpp_std=c++17', 'warning_level=2']
gentrack_demo = executable('gentrack-demo', 'demo.cpp',
  dependencies : [tools_common_dep, threads_dep], cpp_args : tool_cpp_args,
  override_options : tool_opts, install : true)
gentrack_sim = executable('gentrack-sim', 'sim.cpp',
  dependencies : tools_common_dep, cpp_args : tool_cpp_args,
  override_options : tool_opts, install : true)
gentrack_bench = executable('gentrack-bench', 'bench.cpp',
  dependencies : tools_common_dep, cpp_args : tool_cpp_args,
  override_options : tool_opts, install : true)
install_data('gentrack-eval', 'gentrack-compare', 'gentrack-derive', 'gentrack-bench-peers', install_dir : get_option('bindir'), install_mode : 'rwxr-xr-x')
# the scripts read their pinned requirements from beside themselves
install_data('eval_requirements.txt', 'compare_requirements.txt', 'bench_peers_requirements.txt',
  install_dir : get_option('bindir'), install_mode : 'rw-r--r--')
gentrack_eval = files('gentrack-eval')
hog_bench = executable('gentrack-hog-bench', 'hog_bench.cpp', dependencies : tools_common_dep, cpp_args : tool_cpp_args, override_options : tool_opts)
grid_bench = executable('gentrack-grid-bench', 'grid_bench.cpp', dependencies : [gentrack_internal_dep, opencv_dep], cpp_args : tool_cpp_args, override_options : tool_opts)
