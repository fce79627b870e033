gstapp_dep = dependency('gstreamer-app-1.0')
swarmtrack_render = executable('swarmtrack-render', 'render.cpp',
  dependencies : [shell_dep, scene_dep, gstapp_dep],
  install : true,
  install_rpath : '$ORIGIN/..' / get_option('libdir'))

if get_option('tools').allowed()
eval_lib = static_library('swarmtrack-eval',
  'evaluate/metrics.cpp', 'evaluate/dataset.cpp', 'evaluate/runner.cpp',
  'evaluate/mot_metrics.cpp', 'evaluate/mot_baselines.cpp', 'evaluate/mot_sequence.cpp',
  'evaluate/mot_evaluation.cpp', 'evaluate/camshift_tracker.cpp',
  dependencies : [core_dep, meta_dep, gstvideo_dep, gstapp_dep])
eval_dep = declare_dependency(link_with : eval_lib,
  include_directories : include_directories('evaluate'),
  dependencies : [core_dep, meta_dep, gstvideo_dep, gstapp_dep])
swarmtrack_evaluate = executable('swarmtrack-evaluate', 'evaluate/main.cpp',
  dependencies : [eval_dep],
  install : get_option('install-tools'))
endif
