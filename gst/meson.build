plugins_install_dir = get_option('libdir') / 'gstreamer-1.0'

# The particle meta lives in a small library so applications can read it.
libm = meson.get_compiler('c').find_library('m', required : false)
meta_lib = library('gstswarmtrackmeta-1.0', 'particlemeta.c',
  include_directories : inc,
  dependencies : [gst_dep, gstvideo_dep, libm],
  c_args : ['-DBUILDING_GST_SWARMTRACK_META'],
  gnu_symbol_visibility : 'hidden',
  version : meson.project_version(),
  install : true)
meta_dep = declare_dependency(link_with : meta_lib, include_directories : inc,
  dependencies : [gst_dep, gstvideo_dep])
install_headers('../include/gst/swarmtrack/particlemeta.h', subdir : 'gstreamer-1.0/gst/swarmtrack')

gst_shell_sources = files(
  'roi_parse.cpp',          # the roi property's syntax
  'target_requests.cpp',    # the user's targets and their ids
  'track_set.cpp',          # the tracks: follow, associate, rescale, end
  'detector_pace.cpp',      # which frames were the detector's runs
  'frame_convert.cpp',      # frame regions to BGR, in the caps' colorimetry
  'yuv420_to_bgr.cpp',      # 4:2:0 to BGR in one pass, for any matrix and range
  'overlay.cpp',            # shapes drawn on any layout
  'track_drawing.cpp',      # what a track draws
  'track_output.cpp',       # meta and messages
  'base_types.cpp',         # shared enum and flags GTypes
  'base_interface.cpp',     # the base's properties and signals
  'base_streaming.cpp',     # the per-frame step
  'entry_guard.cpp',        # the exception boundary of every entry from GStreamer
  'base_settings.cpp',      # the base's property values and target signals
  'base_events.cpp',        # events and state changes
  'gstswarmtrackbase.cpp',  # the base GObject
  'gstswarmtrack.cpp',
  'gstragdolltrack.cpp',
)

# Everything but plugin registration, so tests can link the same code.
shell_lib = static_library('gstswarmtrack-shell', gst_shell_sources,
  dependencies : [core_dep, meta_dep, gstbase_dep, gstvideo_dep],
  pic : true)
shell_dep = declare_dependency(link_whole : shell_lib,
  include_directories : include_directories('.'),
  dependencies : [core_dep, meta_dep, gstbase_dep, gstvideo_dep])

# The plugin finds the meta library beside its own folder wherever it is installed (a
# staging DESTDIR, any prefix), without ldconfig or LD_LIBRARY_PATH.
gstswarmtrack = library('gstswarmtrack', 'plugin.cpp',
  dependencies : [shell_dep],
  include_directories : config_inc,
  install : true,
  install_dir : plugins_install_dir,
  install_rpath : '$ORIGIN/..')

# A GObject-introspection typelib (GstSwarmtrack-1.0), so Python (PyGObject) reads the meta.
# Not in sanitizer builds: the scanner runs an instrumented program without the runtime.
if get_option('introspection').allowed() and get_option('b_sanitize') == 'none' and find_program('g-ir-scanner', required : get_option('introspection')).found()
  gir = import('gnome').generate_gir(meta_lib,
    sources : ['particlemeta.c', '../include/gst/swarmtrack/particlemeta.h'],
    namespace : 'GstSwarmtrack', nsversion : '1.0',
    identifier_prefix : 'GstSwarmtrack', symbol_prefix : ['gst_swarmtrack', 'gst'],
    includes : ['Gst-1.0'], header : 'gst/swarmtrack/particlemeta.h',
    # The scanner's dumper calls the meta's get_type, which needs GStreamer initialised (as
    # GStreamer's own libraries do it).
    extra_args : ['--quiet', '-I' + meson.project_source_root() / 'include',
      '-DBUILDING_GST_SWARMTRACK_META',
      '--add-init-section=extern void gst_init(gint*,gchar**);' +
      'g_setenv("GST_REGISTRY_1.0", "/no/such/registry.reg", TRUE);' +
      'g_setenv("GST_PLUGIN_PATH_1_0", "", TRUE);' +
      'g_setenv("GST_PLUGIN_SYSTEM_PATH_1_0", "", TRUE);' +
      'gst_init(NULL,NULL);'],
    install : true)
endif

pkg = import('pkgconfig')
pkg.generate(meta_lib, name : 'gstreamer-swarmtrack-1.0',
  description : 'swarmtrack particle metadata', subdirs : 'gstreamer-1.0')
