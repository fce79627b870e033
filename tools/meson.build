gstapp_dep = dependency('gstreamer-app-1.0')
swarmtrack_render = executable('swarmtrack-render', 'render.cpp',
  dependencies : [shell_dep, scene_dep, gstapp_dep],
  install : true)

swarmtrack_evaluate = executable('swarmtrack-evaluate', 'evaluate.cpp',
  dependencies : [gst_dep, gstvideo_dep, opencv_dep],
  install : true)
