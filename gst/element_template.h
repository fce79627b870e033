/* The GObject side of a tracker element, written once: given the element's core tracker
 * (`Core`, built from `Params`, with params(), setParams() and a needsReinit(Params, Params)),
 * its ElementInfo and its Property table, registers a GstSwarmtrackBase subclass whose
 * properties set the core's parameters under the object lock and whose trackers are built
 * from them. An element file is then its enum types, its table, its info and one
 * SWARMTRACK_TRACKER_ELEMENT line. */
#pragma once

#include <iterator>
#include <memory>
#include <new>
#include <string>

#include "entry_guard.h"
#include "gstswarmtrackbase.h"
#include "object_lock.h"
#include "property_table.h"
#include "swarmtrack/target_tracker.h"

namespace swarmtrack {

// What an element says about itself.
template <class Params>
struct ElementInfo {
  const char* name;         // factory and debug category name
  const char* type_name;    // GType name
  const char* long_name;    // metadata
  const char* description;
  GType (*draw_flags)(void);
  // Confidence at which a lost track counts as found: measured on this tracker's own
  // confidence (docs/design/look.md#found-threshold).
  double found_threshold;
  GType (*api_types[6])(void);  // its own enum and flags types, for the documentation
  // Fixes a parameter set that cannot work, and says how; "" when it can (nullptr: always).
  std::string (*check)(Params&);
  // The expected cost of a frame, in ms, for a 64-pixel target on a 2-core machine, by a
  // model measured with swarmtrack-bench (docs/PERFORMANCE.md, "Settings at their extremes");
  // nullptr: no model. A setting that takes it past kSlowFrameMs warns, and again whenever one
  // more than doubles it from there (gst-launch-1.0 sets a line's properties one by one).
  double (*frame_ms)(const Params&);
};

// A frame's time at 30 frames per second: settings expected to cost more warn.
constexpr double kSlowFrameMs = 33.0;

// The warning for settings whose expected cost crossed kSlowFrameMs, or "".
std::string slowSettingsWarning(const char* element, double before_ms, double after_ms);

template <class Core, class Params, const ElementInfo<Params>& kInfo, const auto& kProperties>
class TrackerElement {
 public:
  static GType type() {
    static GType type = 0;
    if (g_once_init_enter(&type)) {
      const GType t = g_type_register_static_simple(
          GST_TYPE_SWARMTRACK_BASE, g_intern_static_string(kInfo.type_name),
          sizeof(GstSwarmtrackBaseClass), classInit, sizeof(Instance), instanceInit,
          GTypeFlags(0));
      g_once_init_leave(&type, t);
    }
    return type;
  }

 private:
  struct Instance {
    GstSwarmtrackBase parent;
    Params params;  // under the object lock
  };
  enum : guint { kPropDraw = 1, kPropFoundThreshold = 2, kPropFirst = 3 };
  static constexpr guint kCount = guint(std::size(kProperties));
  static inline GObjectClass* parent_class_ = nullptr;

  static Params& params(gpointer instance) { return static_cast<Instance*>(instance)->params; }

  static void instanceInit(GTypeInstance* instance, gpointer) {
    new (&params(instance)) Params();
    gst_swarmtrack_base_set_found_threshold(GST_SWARMTRACK_BASE(instance), kInfo.found_threshold);
  }

  static void finalize(GObject* object) {
    params(object).~Params();
    parent_class_->finalize(object);
  }

  static void create(GstSwarmtrackBase* base, TargetTracker* target) {
    target->build(std::make_unique<Core>(params(base)), targetPolicy(params(base)));
  }

  static gboolean configure(GstSwarmtrackBase* base, TargetTracker* target) {
    auto& core = static_cast<Core&>(target->tracker());
    if (needsReinit(core.params(), params(base))) return FALSE;
    core.setParams(params(base));
    target->setPolicy(targetPolicy(params(base)));
    return TRUE;
  }

  static void setProperty(GObject* object, guint id, const GValue* value, GParamSpec* pspec) {
    GstSwarmtrackBase* base = GST_SWARMTRACK_BASE(object);
    base::guarded(base, base::Entry::Property, [&] {
      std::string warning, cost;
      {
        ObjectLock lock(object);
        if (id == kPropDraw) {
          gst_swarmtrack_base_set_draw(base, g_value_get_flags(value));
        } else if (id == kPropFoundThreshold) {
          gst_swarmtrack_base_set_found_threshold(base, g_value_get_double(value));
        } else if (id >= kPropFirst && id < kPropFirst + kCount) {
          const double before_ms = kInfo.frame_ms ? kInfo.frame_ms(params(object)) : 0.0;
          property_set(kProperties[id - kPropFirst], params(object), value, &warning);
          if (warning.empty() && kInfo.check) warning = kInfo.check(params(object));
          if (kInfo.frame_ms)
            cost = slowSettingsWarning(kInfo.name, before_ms, kInfo.frame_ms(params(object)));
          gst_swarmtrack_base_settings_changed(base);
        } else {
          G_OBJECT_WARN_INVALID_PROPERTY_ID(object, id, pspec);
        }
      }
      if (!warning.empty()) gst_swarmtrack_base_warn(base, warning.c_str());
      if (!cost.empty()) gst_swarmtrack_base_warn_cost(base, cost.c_str());
    });
  }

  static void getProperty(GObject* object, guint id, GValue* value, GParamSpec* pspec) {
    GstSwarmtrackBase* base = GST_SWARMTRACK_BASE(object);
    base::guarded(base, base::Entry::Property, [&] {
      ObjectLock lock(object);
      if (id == kPropDraw)
        g_value_set_flags(value, gst_swarmtrack_base_get_draw(base));
      else if (id == kPropFoundThreshold)
        g_value_set_double(value, gst_swarmtrack_base_get_found_threshold(base));
      else if (id >= kPropFirst && id < kPropFirst + kCount)
        property_get(kProperties[id - kPropFirst], params(object), value);
      else
        G_OBJECT_WARN_INVALID_PROPERTY_ID(object, id, pspec);
    });
  }

  static void classInit(gpointer klass, gpointer) {
    parent_class_ = G_OBJECT_CLASS(g_type_class_peek_parent(klass));
    GObjectClass* gobject_class = G_OBJECT_CLASS(klass);
    gobject_class->set_property = setProperty;
    gobject_class->get_property = getProperty;
    gobject_class->finalize = finalize;
    GstSwarmtrackBaseClass* base_class = static_cast<GstSwarmtrackBaseClass*>(klass);
    base_class->create_tracker = create;
    base_class->configure_tracker = configure;
    GST_DEBUG_CATEGORY_INIT(base_class->debug_category, kInfo.name, 0, kInfo.long_name);

    gst_swarmtrack_base_class_install_draw(gobject_class, kPropDraw, kInfo.draw_flags());
    gst_swarmtrack_base_class_install_found_threshold(gobject_class, kPropFoundThreshold,
                                                      kInfo.found_threshold);
    const Params defaults;
    const GParamFlags rw = GParamFlags(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                       GST_PARAM_MUTABLE_PLAYING);
    for (guint i = 0; i < kCount; ++i)
      g_object_class_install_property(gobject_class, kPropFirst + i,
                                      property_spec(kProperties[i], defaults, rw));
    gst_element_class_set_static_metadata(GST_ELEMENT_CLASS(klass), kInfo.long_name,
                                          "Filter/Analyzer/Video", kInfo.description,
                                          "swarmtrack developers");
    gst_type_mark_as_plugin_api(kInfo.draw_flags(), GstPluginAPIFlags(0));
    for (auto type : kInfo.api_types)
      if (type) gst_type_mark_as_plugin_api(type(), GstPluginAPIFlags(0));
  }
};

}  // namespace swarmtrack

/* Defines gst_<element>_get_type() and the element's registration, for plugin_init. */
#define SWARMTRACK_TRACKER_ELEMENT(element, Core, Params, info, properties) \
  GType gst_##element##_get_type (void) \
  { \
    return swarmtrack::TrackerElement < Core, Params, info, properties >::type (); \
  } \
  GST_ELEMENT_REGISTER_DEFINE (element, info.name, GST_RANK_NONE, gst_##element##_get_type ())
