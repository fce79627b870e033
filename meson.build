project('swarmtrack', 'cpp', 'c',
  version : '0.1.0',
  license : 'LGPL-2.1-or-later',
  meson_version : '>= 1.0',
  default_options : ['cpp_std=c++17', 'warning_level=2', 'optimization=3', 'debug=true'])

opencv_dep = dependency('opencv4', version : '>= 4.5')
eigen_dep = dependency('eigen3', version : '>= 3.3')
gst_dep = dependency('gstreamer-1.0', version : '>= 1.20')
gstbase_dep = dependency('gstreamer-base-1.0', version : '>= 1.20')
gstvideo_dep = dependency('gstreamer-video-1.0', version : '>= 1.20')
thread_dep = dependency('threads')

inc = include_directories('include')

# The package's name, version and origin, for the plugin's description (config.h).
conf = configuration_data()
conf.set_quoted('PACKAGE', meson.project_name())
conf.set_quoted('PACKAGE_VERSION', meson.project_version())
conf.set_quoted('PACKAGE_ORIGIN', 'https://github.com/swarmtrack/swarmtrack')
configure_file(output : 'config.h', configuration : conf)
config_inc = include_directories('.')

subdir('src')
subdir('tools/scene')
subdir('gst')
subdir('tools')
if get_option('benchmarks').allowed()
  subdir('bench')
endif
if get_option('fuzzing')
  subdir('fuzz')
endif
gtest_dep = dependency('gtest', main : false, required : get_option('tests'))
gstcheck_dep = dependency('gstreamer-check-1.0', required : get_option('tests'))
if gtest_dep.found() and gstcheck_dep.found()
  subdir('tests')
endif
