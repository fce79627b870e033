core_sources = files(
  'camshift_tracker.cpp',
  'cell_features.cpp',
  'colour_contrast.cpp',
  'correlation_filter.cpp',
  'correlation_visual.cpp',
  'distractors.cpp',
  'feature_maps.cpp',
  'layout.cpp',
  'noise_wave.cpp',
  'patch_matcher.cpp',
  'square_sampler.cpp',
  'pheromone_map.cpp',
  'ragdoll.cpp',
  'ragdoll_tracker.cpp',
  'steering.cpp',
  'swarm_tracker.cpp',
  'tracker.cpp',
  'view_bank.cpp',
)

# Under ThreadSanitizer the core stays uninstrumented: it runs on the streaming thread only
# (OpenCV's pool is serialised in the TSan tests), and instrumenting every pixel read of the
# template matching made the TSan tests some 30 times slower. What the threads share lives in
# gst/, which is instrumented.
core_args = []

core_lib = static_library('swarmtrack-core', core_sources,
  include_directories : inc,
  cpp_args : core_args,
  dependencies : [opencv_dep, eigen_dep],
  pic : true,
  install : false)

core_dep = declare_dependency(link_with : core_lib, include_directories : inc,
  dependencies : [opencv_dep, eigen_dep])
