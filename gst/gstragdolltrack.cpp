#include "gstragdolltrack.h"
#include "object_lock.h"

#include "property_helpers.h"
#include "swarmtrack/ragdoll_tracker.h"

GST_DEBUG_CATEGORY_STATIC (gst_ragdolltrack_debug);
#define GST_CAT_DEFAULT gst_ragdolltrack_debug

using swarmtrack::RagdollParams;

struct _GstRagdolltrack {
  GstTrackerBase parent;
  RagdollParams params;         // under the object lock
};

G_DEFINE_TYPE (GstRagdolltrack, gst_ragdolltrack, GST_TYPE_TRACKER_BASE);
GST_ELEMENT_REGISTER_DEFINE (ragdolltrack, "ragdolltrack", GST_RANK_NONE,
    GST_TYPE_RAGDOLLTRACK);

SWARMTRACK_DEFINE_GTYPE (layout_get_type, enum, Enum, "GstRagdolltrackLayout",
    {int (swarmtrack::Layout::SimpleGrid), "Grid, 4 neighbours linked", "simple-grid"},
    {int (swarmtrack::Layout::RigidGrid), "Grid, 8 neighbours linked", "rigid-grid"},
    {int (swarmtrack::Layout::DelaunayGrid), "Grid, Delaunay links", "delaunay-grid"},
    {int (swarmtrack::Layout::Klt), "KLT corners, Delaunay links", "klt"},
    {int (swarmtrack::Layout::Salient),
        "Scale-space (SIFT) keypoints sized by their scale, Delaunay links", "salient"})
SWARMTRACK_DEFINE_GTYPE (update_get_type, enum, Enum, "GstRagdolltrackUpdate",
    {int (swarmtrack::UpdatePolicy::None), "Never update the views", "none"},
    {int (swarmtrack::UpdatePolicy::Full), "Context-based updates, any view may go", "full"},
    {int (swarmtrack::UpdatePolicy::Canonic),
        "Context-based updates, the first frame's view stays", "canonic"})
SWARMTRACK_DEFINE_GTYPE (mass_get_type, enum, Enum, "GstRagdolltrackMass",
    {int (swarmtrack::MassPolicy::Matching), "Match quality of the best view", "matching"},
    {int (swarmtrack::MassPolicy::Utility), "Utility of the best view", "utility"},
    {int (swarmtrack::MassPolicy::MatchingUtility), "Match quality x utility",
        "matching-utility"},
    {int (swarmtrack::MassPolicy::WorstView), "Match quality of the worst view", "worst-view"},
    {int (swarmtrack::MassPolicy::LinkStress), "Lighter when its links are stressed",
        "link-stress"},
    {int (swarmtrack::MassPolicy::Uniform), "All the same", "uniform"})
SWARMTRACK_DEFINE_GTYPE (visual_get_type, enum, Enum, "GstRagdolltrackVisual",
    {int (swarmtrack::VisualProcess::Ssd), "SSD templates (thesis 5.4.2)", "ssd"},
    {int (swarmtrack::VisualProcess::Correlation),
        "Correlation filter on gradient cells and colour, learnt against the context, with "
        "a scale filter (thesis 7.3)", "correlation"})

enum {
  PROP_0,
  PROP_LAYOUT, PROP_UPDATE, PROP_MASS, PROP_VISUAL, PROP_ADAPT_SCALE, PROP_ROOT, PROP_PARTNER_SWARM,
  PROP_FIRST_NUMERIC,
};

using NumericProperty = swarmtrack::NumericProperty < RagdollParams >;
static const NumericProperty numeric[] = {
  {"iterations", "Iterations", "Relaxation passes per frame: more is stiffer", 0, 100, true,
      SWARMTRACK_FIELD (RagdollParams, iterations)},
  {"view-bank-size", "View bank size", "Views each particle remembers", 1, 16, true,
      SWARMTRACK_FIELD (RagdollParams, bank_capacity)},
  {"template-size", "Template size", "Side every view is resampled to, pixels (odd)", 3, 63,
      true, SWARMTRACK_FIELD (RagdollParams, template_size)},
  {"search-factor", "Search factor", "Search window side over template side", 1, 9, true,
      SWARMTRACK_FIELD (RagdollParams, search_factor)},
  {"particle-size", "Particle size",
      "Particle side as a fraction of the box's smaller side (salient layouts use their scale)",
      0.02, 1.0, false, SWARMTRACK_FIELD (RagdollParams, layout_params.particle_fraction)},
  {"min-variance", "Minimum variance",
      "Patches with less colour variance are left out of the layout", 0, 10000, false,
      SWARMTRACK_FIELD (RagdollParams, layout_params.min_variance)},
  {"max-particles", "Maximum particles", "At most this many particles", 1, 5000, true,
      SWARMTRACK_FIELD (RagdollParams, layout_params.max_particles)},
  {"distractors", "Distractors",
      "Look-alikes the root remembers (what came second to its match); it prefers places "
      "unlike them (0: it searches by likeness to its views alone)", 0, 16, true,
      SWARMTRACK_FIELD (RagdollParams, distractors)},
  {"colour-weight", "Colour weight",
      "How much the root's choice of place weighs how object-like the colours there are "
      "(against the ring around the first box) beside its templates (0: templates only)",
      0.0, 1.0, false, SWARMTRACK_FIELD (RagdollParams, colour_weight)},
  {"partner-reach", "Partner reach",
      "How far apart (in box diagonals) the ragdoll and its partner swarm must be before the "
      "surer one moves the other onto its target; nearer, both are on the object (0: at any "
      "distance)", 0.0, 10.0, false, SWARMTRACK_FIELD (RagdollParams, partner_reach)},
  {"wait-below", "Wait below",
      "Below this confidence the ragdoll waits where it is (no motion, no learning) until the "
      "object is seen again; apart from the reported lost-threshold", 0.0, 1.0, false,
      SWARMTRACK_FIELD (RagdollParams, wait_below)},
  {"root-trust", "Root trust",
      "A root whose first-frame view answers below this (against its first frames) stays "
      "where it was and leads nobody", 0.0, 1.0, false,
      SWARMTRACK_FIELD (RagdollParams, root_trust)},
};

static gboolean
configure (GstTrackerBase * base, swarmtrack::Tracker * tracker)
{
  return swarmtrack::configure_core < swarmtrack::RagdollTracker > (tracker, GST_RAGDOLLTRACK (base)->params);
}

static swarmtrack::Tracker *
create (GstTrackerBase * base)
{
  return new swarmtrack::RagdollTracker (GST_RAGDOLLTRACK (base)->params);
}

static void
gst_ragdolltrack_set_property (GObject * object, guint id, const GValue * value,
    GParamSpec * pspec)
{
  GstRagdolltrack *self = GST_RAGDOLLTRACK (object);
  RagdollParams & p = self->params;

  TRACKER_OBJECT_LOCK (self);
  if (!swarmtrack::set_numeric (numeric, PROP_FIRST_NUMERIC, id, p, value)) {
    switch (id) {
      case PROP_LAYOUT: p.layout = swarmtrack::Layout (g_value_get_enum (value)); break;
      case PROP_UPDATE: p.update = swarmtrack::UpdatePolicy (g_value_get_enum (value)); break;
      case PROP_MASS: p.mass = swarmtrack::MassPolicy (g_value_get_enum (value)); break;
      case PROP_VISUAL: p.visual = swarmtrack::VisualProcess (g_value_get_enum (value)); break;
      case PROP_ADAPT_SCALE: p.adapt_scale = g_value_get_boolean (value); break;
      case PROP_ROOT: p.root = g_value_get_boolean (value); break;
      case PROP_PARTNER_SWARM: p.partner_swarm = g_value_get_boolean (value); break;
      default: G_OBJECT_WARN_INVALID_PROPERTY_ID (object, id, pspec); break;
    }
  }
  gst_tracker_base_settings_changed (GST_TRACKER_BASE (self));
  TRACKER_OBJECT_UNLOCK (self);
}

static void
gst_ragdolltrack_get_property (GObject * object, guint id, GValue * value,
    GParamSpec * pspec)
{
  GstRagdolltrack *self = GST_RAGDOLLTRACK (object);
  const RagdollParams & p = self->params;

  TRACKER_OBJECT_LOCK (self);
  if (!swarmtrack::get_numeric (numeric, PROP_FIRST_NUMERIC, id, p, value)) {
    switch (id) {
      case PROP_LAYOUT: g_value_set_enum (value, int (p.layout)); break;
      case PROP_UPDATE: g_value_set_enum (value, int (p.update)); break;
      case PROP_MASS: g_value_set_enum (value, int (p.mass)); break;
      case PROP_VISUAL: g_value_set_enum (value, int (p.visual)); break;
      case PROP_ADAPT_SCALE: g_value_set_boolean (value, p.adapt_scale); break;
      case PROP_ROOT: g_value_set_boolean (value, p.root); break;
      case PROP_PARTNER_SWARM: g_value_set_boolean (value, p.partner_swarm); break;
      default: G_OBJECT_WARN_INVALID_PROPERTY_ID (object, id, pspec); break;
    }
  }
  TRACKER_OBJECT_UNLOCK (self);
}

static void
gst_ragdolltrack_init (GstRagdolltrack * self)
{
  new (&self->params) RagdollParams ();
}

static void
gst_ragdolltrack_finalize (GObject * object)
{
  GST_RAGDOLLTRACK (object)->params.~RagdollParams ();
  G_OBJECT_CLASS (gst_ragdolltrack_parent_class)->finalize (object);
}

static void
gst_ragdolltrack_class_init (GstRagdolltrackClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstTrackerBaseClass *base_class = GST_TRACKER_BASE_CLASS (klass);
  const RagdollParams d;
  const GParamFlags rw = GParamFlags (G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
      GST_PARAM_MUTABLE_PLAYING);

  GST_DEBUG_CATEGORY_INIT (gst_ragdolltrack_debug, "ragdolltrack", 0, "ragdolltrack element");
  gobject_class->set_property = gst_ragdolltrack_set_property;
  gobject_class->get_property = gst_ragdolltrack_get_property;
  gobject_class->finalize = gst_ragdolltrack_finalize;
  base_class->create_tracker = create;
  base_class->configure_tracker = configure;

  swarmtrack::install_numeric (gobject_class, numeric, PROP_FIRST_NUMERIC, d, rw);
  g_object_class_install_property (gobject_class, PROP_LAYOUT,
      g_param_spec_enum ("layout", "Layout", "Where particles go and how they are linked",
          layout_get_type (), int (d.layout), rw));
  g_object_class_install_property (gobject_class, PROP_UPDATE,
      g_param_spec_enum ("update", "Update", "How view banks take new views",
          update_get_type (), int (d.update), rw));
  g_object_class_install_property (gobject_class, PROP_MASS,
      g_param_spec_enum ("mass", "Mass", "What makes a particle heavy (it pulls the others)",
          mass_get_type (), int (d.mass), rw));
  g_object_class_install_property (gobject_class, PROP_VISUAL,
      g_param_spec_enum ("visual", "Visual process",
          "How the root sees: SSD templates, or a correlation filter that learns what sets "
          "the object apart from its context and follows its scale (the other particles keep "
          "their templates)", visual_get_type (), int (d.visual), rw));
  g_object_class_install_property (gobject_class, PROP_ADAPT_SCALE,
      g_param_spec_boolean ("adapt-scale", "Adapt scale",
          "The ragdoll follows the object's scale: the correlation root's scale filter, or "
          "(with SSD) the links stretching or shrinking together",
          d.adapt_scale, rw));
  g_object_class_install_property (gobject_class, PROP_ROOT,
      g_param_spec_boolean ("root", "Root particle",
          "A particle covering the whole object, linked to every other, searches first and "
          "its motion predicts where the others search", d.root, rw));
  g_object_class_install_property (gobject_class, PROP_PARTNER_SWARM,
      g_param_spec_boolean ("partner-swarm", "Partner swarm",
          "A tracking swarm runs beside the ragdoll; when one of the two is clearly more "
          "confident, it moves the other onto its target", d.partner_swarm, rw));

  gst_element_class_set_static_metadata (GST_ELEMENT_CLASS (klass),
      "Ragdoll tracker", "Filter/Analyzer/Video",
      "Tracks an object with a sentient ragdoll: template-matching particles held together "
      "by distance constraints; attaches ROI and particle (with links) metadata and can draw "
      "the track", "swarmtrack developers");
  gst_type_mark_as_plugin_api (layout_get_type (), GstPluginAPIFlags (0));
  gst_type_mark_as_plugin_api (update_get_type (), GstPluginAPIFlags (0));
  gst_type_mark_as_plugin_api (mass_get_type (), GstPluginAPIFlags (0));
  gst_type_mark_as_plugin_api (visual_get_type (), GstPluginAPIFlags (0));
}
