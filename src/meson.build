core_sources = files(
  'camshift_tracker.cpp',
  'cell_features.cpp',
  'colour_contrast.cpp',
  'colour_response.cpp',
  'scale_filter.cpp',
  'correlation_filter.cpp',
  'correlation_visual.cpp',
  'distractors.cpp',
  'feature_maps.cpp',
  'first_look.cpp',
  'layout.cpp',
  'ncc_surface.cpp',
  'noise_wave.cpp',
  'patch_matcher.cpp',
  'square_sampler.cpp',
  'pheromone_map.cpp',
  'ragdoll.cpp',
  'ragdoll_tracker.cpp',
  'steering.cpp',
  'swarm_tracker.cpp',
  'tracker.cpp',
  'track_verdict.cpp',
  'view_bank.cpp',
)

core_lib = static_library('swarmtrack-core', core_sources,
  include_directories : inc,
  dependencies : [opencv_dep, eigen_dep],
  pic : true,
  install : false)

core_dep = declare_dependency(link_with : core_lib, include_directories : inc,
  dependencies : [opencv_dep, eigen_dep])
