scene_lib = static_library('swarmtrack-scene', 'synthetic_scene.cpp',
  dependencies : [opencv_dep], pic : true)
scene_dep = declare_dependency(link_with : scene_lib,
  include_directories : include_directories('.'), dependencies : [opencv_dep])
