gtest_dep = dependency('gtest', main : true, required : true)
gstcheck_dep = dependency('gstreamer-check-1.0')

core_tests = {
  'noise_wave' : 'test_noise_wave.cpp',
  'steering' : 'test_steering.cpp',
  'feature_maps' : 'test_feature_maps.cpp',
  'swarm_tracker' : 'test_swarm_tracker.cpp',
}
foreach name, src : core_tests
  exe = executable('test_' + name, src, dependencies : [core_dep, scene_dep, gtest_dep])
  test(name, exe, suite : 'core', timeout : 120)
endforeach
