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

subdir('src')
subdir('tools/scene')
subdir('gst')
subdir('tools')
subdir('bench')
if get_option('fuzzing')
  subdir('fuzz')
endif
if get_option('tests')
  subdir('tests')
endif
