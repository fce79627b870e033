# Test programs get our main (tests/gtest_main.cpp): all skipped exits 77 (meson's SKIP), and
# SWARMTRACK_NO_SKIPS=1 makes any skip a failure. protocol 'gtest' puts every test case, with
# its skips, in meson-logs/testlog.junit.xml.
gtest_main_dep = declare_dependency(dependencies : gtest_dep,
  link_with : static_library('swarmtrack-gtest-main', 'gtest_main.cpp', 'thread_pool_backend.cpp',
    dependencies : [gtest_dep, opencv_dep]))

core_tests = {
  'aperture' : 'test_aperture.cpp',
  'noise_wave' : 'test_noise_wave.cpp',
  'steering' : 'test_steering.cpp',
  'feature_maps' : 'test_feature_maps.cpp',
  'pheromone_map' : 'test_pheromone_map.cpp',
  'swarm_tracker' : 'test_swarm_tracker.cpp',
  'ragdoll' : 'test_ragdoll.cpp',
  'correlation' : 'test_correlation.cpp',
  'assignment' : 'test_assignment.cpp',
  'target_tracker' : 'test_target_tracker.cpp',
}
foreach name, src : core_tests
  exe = executable('test_' + name, src, dependencies : [core_dep, scene_dep, gtest_main_dep])
  test(name, exe, suite : 'core', timeout : 120, protocol : 'gtest')
  if name == 'ragdoll'
    # The SSD's and the sampler's 128-bit paths too, where the processor would take the AVX2 ones.
    test('ragdoll_matcher_without_avx2', exe, suite : 'core', protocol : 'gtest',
      args : ['--gtest_filter=Matcher.*'], env : ['OPENCV_CPU_DISABLE=AVX2'])
  endif
endforeach

# The plugin's plain C++ parts, without GStreamer running.
test('track_set', executable('test_track_set', 'test_track_set.cpp',
    dependencies : [shell_dep, gtest_main_dep]), suite : 'element', protocol : 'gtest')

# The cores' per-frame allocations, and the elements' drawing.
test('allocations', executable('test_allocations', 'test_allocations.cpp',
    dependencies : [shell_dep, scene_dep, gtest_main_dep]), suite : 'core', timeout : 120,
  protocol : 'gtest')

support_lib = static_library('gst-test-support', 'gst_test_support.cpp',
  dependencies : [shell_dep, gstcheck_dep, gtest_dep])
element_test_deps = [shell_dep, scene_dep, gstcheck_dep, gtest_dep]
foreach name : ['frame_convert', 'element', 'element_rules', 'confidence', 'reliability',
    'reacquisition']
  exe = executable('test_' + name, 'test_' + name + '.cpp',
    link_with : support_lib, dependencies : element_test_deps + [gtest_main_dep])
  test(name, exe, suite : 'element', timeout : 300, protocol : 'gtest',
    env : ['GST_PLUGIN_SYSTEM_PATH_1_0=', 'GST_REGISTRY_UPDATE=no'])
  if name == 'reacquisition'
    # NccSurface's 128-bit cross term, which AVX2 processors otherwise never run.
    test('ncc_without_avx2', exe, suite : 'core', protocol : 'gtest',
      args : ['--gtest_filter=NccSurface.*'],
      env : ['OPENCV_CPU_DISABLE=AVX2,AVX512_SKX', 'GST_PLUGIN_SYSTEM_PATH_1_0=',
             'GST_REGISTRY_UPDATE=no'])
  endif
endforeach

# The soak: 3,000 frames per element here; `swarmtrack-soak ELEMENT 100000` is the long run.
soak = executable('swarmtrack-soak', 'soak.cpp', link_with : support_lib,
  dependencies : element_test_deps)
foreach element : ['swarmtrack', 'ragdolltrack']
  test('soak_' + element, soak, args : [element, '3000'], suite : 'element', timeout : 300,
    env : ['GST_PLUGIN_SYSTEM_PATH_1_0=', 'GST_REGISTRY_UPDATE=no'])
endforeach

# The script tests start uninstrumented programs (gst-launch-1.0, python3) that would load an
# instrumented plugin: they run in the plain build only.
scripts_tests = get_option('b_sanitize') == 'none'

pipelines_test = executable('test_pipelines', 'test_pipelines.cpp',
  dependencies : [gst_dep, gtest_main_dep],
  cpp_args : ['-DSWARMTRACK_SOURCE_DIR="' + meson.project_source_root() + '"'])
if scripts_tests
test('pipelines', pipelines_test, suite : 'user', timeout : 300, depends : gstswarmtrack,
  protocol : 'gtest',
  env : ['GST_PLUGIN_PATH=' + meson.project_build_root() / 'gst'])
endif

# Tests that load the built plugin each keep their own registry in the build folder: an
# uninstrumented gst-plugin-scanner cannot load a sanitizer build's plugin, and a shared
# registry would then remember it as broken for every later test.
plugin_path = 'GST_PLUGIN_PATH=' + meson.project_build_root() / 'gst'
registry_dir = meson.project_build_root() / 'tests'

render_test = find_program('test_render.sh')
# scripts/main-job too, told to run this build (SWARMTRACK_BUILD) rather than build/.
main_job_args = [swarmtrack_render.full_path()]
if scripts_tests
  main_job_args += [meson.project_source_root() / 'scripts' / 'main-job']
endif
test('main_job', render_test, suite : 'user', timeout : 300,
  args : main_job_args, depends : [gstswarmtrack, swarmtrack_render],
  env : [plugin_path, 'GST_REGISTRY=' + registry_dir / 'main_job-registry.bin',
         'SWARMTRACK_BUILD=' + meson.project_build_root()])

# A Python with PyGObject, for the Python example and the installed typelib: the one that runs
# meson (Debian's, whose PyGObject the distribution packages), else the first python3 on PATH
# that has it (not whichever is first: a pyenv one has no PyGObject).
pymod = import('python')
python_gi = pymod.find_installation(modules : ['gi'], required : false)
if not python_gi.found()
  python_gi = pymod.find_installation('python3', modules : ['gi'], required : false)
endif

# meson install into a scratch folder, and the plugin loaded from there (the plain build: an
# uninstrumented gst-inspect-1.0 cannot load a sanitizer build's plugin).
if scripts_tests
test('install', find_program('test_install.sh'), suite : 'user', timeout : 120,
  args : [meson.project_build_root(), python_gi.found() ? python_gi.full_path() : ''],
  depends : [gstswarmtrack, swarmtrack_render])
endif

if is_variable('eval_dep')
metrics_test = executable('test_metrics', 'test_metrics.cpp', dependencies : [eval_dep, gtest_main_dep])
test('metrics', metrics_test, suite : 'evaluation', protocol : 'gtest')
endif
make_sequence = executable('make_sequence', 'make_sequence.cpp', dependencies : [scene_dep])
if scripts_tests and is_variable('swarmtrack_evaluate')
test('evaluate', find_program('test_evaluate.sh'), suite : 'evaluation', timeout : 300,
  args : [swarmtrack_evaluate.full_path(), make_sequence.full_path()],
  depends : [gstswarmtrack, swarmtrack_evaluate, make_sequence],
  env : ['GST_PLUGIN_PATH=' + meson.project_build_root() / 'gst'])
endif

if scripts_tests and python_gi.found() and is_variable('gir')
test('python_example', find_program('test_read_tracks.sh'), suite : 'user', timeout : 120,
  args : [python_gi.full_path(), meson.project_source_root() / 'pipelines' / 'read-tracks.py'],
  depends : [gstswarmtrack, gir[1]],
  env : ['GST_PLUGIN_PATH=' + meson.project_build_root() / 'gst',
         'GI_TYPELIB_PATH=' + meson.project_build_root() / 'gst',
         'LD_LIBRARY_PATH=' + meson.project_build_root() / 'gst'])
endif

facedetect_test = executable('test_facedetect', 'test_facedetect.cpp',
  dependencies : [gstcheck_dep, gstvideo_dep, opencv_dep, gtest_main_dep])
test('facedetect', facedetect_test, suite : 'element', timeout : 120, depends : gstswarmtrack,
  protocol : 'gtest',
  # GST_REGISTRY_FORK=no: it needs the plugin, so the scan runs in this (instrumented) process.
  env : [plugin_path, 'GST_REGISTRY_FORK=no',
         'GST_REGISTRY=' + registry_dir / 'facedetect-registry.bin'])

meta_test = executable('test_meta_transform', 'test_meta_transform.cpp',
  dependencies : [meta_dep, gstcheck_dep, gtest_main_dep])
test('meta_transform', meta_test, suite : 'element', protocol : 'gtest')
