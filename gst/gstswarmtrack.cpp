#include "gstswarmtrack.h"
#include "object_lock.h"

#include "property_helpers.h"
#include "swarmtrack/swarm_tracker.h"

GST_DEBUG_CATEGORY_STATIC (gst_swarmtrack_debug);
#define GST_CAT_DEFAULT gst_swarmtrack_debug

using swarmtrack::SwarmParams;

struct _GstSwarmtrack {
  GstTrackerBase parent;
  SwarmParams params;           // under the object lock
};

G_DEFINE_TYPE (GstSwarmtrack, gst_swarmtrack, GST_TYPE_TRACKER_BASE);
GST_ELEMENT_REGISTER_DEFINE (swarmtrack, "swarmtrack", GST_RANK_NONE, GST_TYPE_SWARMTRACK);

/* ---- enum and flag types ---- */

SWARMTRACK_DEFINE_GTYPE (scent_flags_get_type, flags, Flags, "GstSwarmtrackScent",
    {swarmtrack::kScentColour, "RGB colour", "colour"},
    {swarmtrack::kScentLbp, "Simplified LBP texture code", "lbp"},
    {swarmtrack::kScentGradient, "Sobel gradient magnitude", "gradient"},
    {swarmtrack::kScentLaplacian, "Laplacian zero crossings (gradient above 16)", "laplacian"})
SWARMTRACK_DEFINE_GTYPE (intensity_flags_get_type, flags, Flags, "GstSwarmtrackIntensity",
    {swarmtrack::kIntensityGradient, "Gradient magnitude", "gradient"},
    {swarmtrack::kIntensityInvertedGradient, "1 - gradient magnitude", "inverted-gradient"},
    {swarmtrack::kIntensityMotion, "1 + frame difference", "motion"},
    {swarmtrack::kIntensitySalient, "Halved away from KLT points", "salient"},
    {swarmtrack::kIntensityPheromone, "1 + pheromone concentration", "pheromone"})
SWARMTRACK_DEFINE_GTYPE (combination_get_type, enum, Enum, "GstSwarmtrackCombination",
    {int (swarmtrack::IntensityCombination::Product), "Product of intensities (4.11)", "product"},
    {int (swarmtrack::IntensityCombination::Average), "Mean of intensities (4.12)", "average"})
SWARMTRACK_DEFINE_GTYPE (weighting_get_type, enum, Enum, "GstSwarmtrackWeighting",
    {int (swarmtrack::Weighting::Static), "The rule weights as set", "static"},
    {int (swarmtrack::Weighting::NoiseWave),
        "Per particle and rule, a smooth random wave with the set weight as mean", "noise-wave"})
SWARMTRACK_DEFINE_GTYPE (preprocess_get_type, enum, Enum, "GstSwarmtrackPreprocess",
    {int (swarmtrack::Preprocess::None), "None", "none"},
    {int (swarmtrack::Preprocess::Gaussian), "Gaussian blur as wide as the window", "gaussian"},
    {int (swarmtrack::Preprocess::Median), "5x5 median", "median"},
    {int (swarmtrack::Preprocess::Bilateral), "5x5 bilateral (range 64)", "bilateral"})

/* ---- numeric properties, described once ---- */

enum {
  PROP_0,
  PROP_SCENT, PROP_INTENSITY, PROP_COMBINATION, PROP_WEIGHTS, PROP_PREPROCESS,
  PROP_WEIGHTED_WINDOWS, PROP_TIREDNESS, PROP_SEED,
  PROP_FIRST_NUMERIC,
};

using NumericProperty = swarmtrack::NumericProperty < SwarmParams >;
static const NumericProperty numeric[] = {
  {"particles", "Particles", "About how many particles make the swarm", 1, 20000, true,
      SWARMTRACK_FIELD (SwarmParams, particles)},
  {"window", "Window", "Side n of each particle's hunting window, pixels (odd)", 3, 101, true,
      SWARMTRACK_FIELD (SwarmParams, window)},
  {"scent-list-size", "Scent list size", "Scents each particle remembers", 1, 16, true,
      SWARMTRACK_FIELD (SwarmParams, scent_list_size)},
  {"pyramid-levels", "Pyramid levels",
      "Uncomfortable particles search up to 2^levels wider windows (0 = off)", 0, 4, true,
      SWARMTRACK_FIELD (SwarmParams, pyramid_levels)},
  {"delta", "Delta", "Scent bandwidth on the RGB scale: lower is more selective", 0.1, 255,
      false, SWARMTRACK_FIELD (SwarmParams, delta)},
  {"salient-radius", "Salient radius", "Salient point neighbourhood lambda, pixels", 0.5, 50,
      false, SWARMTRACK_FIELD (SwarmParams, salient_radius)},
  {"momentum", "Momentum", "w0: fraction of the previous velocity kept", 0, 1, false,
      SWARMTRACK_FIELD (SwarmParams, momentum)},
  {"hunt", "Hunt weight", "w1: pull towards the preys", 0, 10, false,
      SWARMTRACK_FIELD (SwarmParams, hunt)},
  {"cohesion", "Cohesion weight", "w2: pull towards the flockmates' weighted centre", 0, 10,
      false, SWARMTRACK_FIELD (SwarmParams, cohesion)},
  {"alignment", "Alignment weight", "w3: follow the flockmates' weighted velocity", 0, 10,
      false, SWARMTRACK_FIELD (SwarmParams, alignment)},
  {"separation", "Separation weight", "w4: push away from flockmates closer than n/2", 0, 10,
      false, SWARMTRACK_FIELD (SwarmParams, separation)},
  {"exploration", "Exploration",
      "Random steps of up to this many half-windows for particles without comfort (0 = off)",
      0, 10, false, SWARMTRACK_FIELD (SwarmParams, exploration)},
  {"evaporation", "Evaporation", "Fraction of the pheromones that evaporates each frame", 0, 1,
      false, SWARMTRACK_FIELD (SwarmParams, evaporation)},
  {"min-objectness", "Minimum objectness",
      "A particle whose prey colour is not this object-like (P(object | colour) against the "
      "ring around the first box) hunts the most object-like colour of its window instead; "
      "0 keeps every prey", 0, 1, false, SWARMTRACK_FIELD (SwarmParams, min_objectness)},
  {"wave-min-step", "Noise wave minimum step",
      "Noise-wave weights: the slowest change per frame (1/longest section)", 0.001, 1, false,
      SWARMTRACK_FIELD (SwarmParams, wave_min_step)},
  {"wave-max-step", "Noise wave maximum step",
      "Noise-wave weights: the fastest change per frame (1/shortest section)", 0.001, 1, false,
      SWARMTRACK_FIELD (SwarmParams, wave_max_step)},
};

static gboolean
configure (GstTrackerBase * base, swarmtrack::Tracker * tracker)
{
  return swarmtrack::configure_core < swarmtrack::SwarmTracker > (tracker, GST_SWARMTRACK (base)->params);
}

static swarmtrack::Tracker *
create (GstTrackerBase * base)
{
  return new swarmtrack::SwarmTracker (GST_SWARMTRACK (base)->params);
}

static void
gst_swarmtrack_set_property (GObject * object, guint id, const GValue * value,
    GParamSpec * pspec)
{
  GstSwarmtrack *self = GST_SWARMTRACK (object);
  SwarmParams & p = self->params;

  TRACKER_OBJECT_LOCK (self);
  if (!swarmtrack::set_numeric (numeric, PROP_FIRST_NUMERIC, id, p, value)) {
    switch (id) {
      case PROP_SCENT:
        p.scent = g_value_get_flags (value);
        if (!p.scent) {
          GST_WARNING_OBJECT (self, "an empty scent means nothing to hunt: using colour");
          p.scent = swarmtrack::kScentColour;
        }
        break;
      case PROP_INTENSITY:
        p.intensity = g_value_get_flags (value);
        break;
      case PROP_COMBINATION:
        p.combination = swarmtrack::IntensityCombination (g_value_get_enum (value));
        break;
      case PROP_WEIGHTS:
        p.weighting = swarmtrack::Weighting (g_value_get_enum (value));
        break;
      case PROP_PREPROCESS:
        p.preprocess = swarmtrack::Preprocess (g_value_get_enum (value));
        break;
      case PROP_WEIGHTED_WINDOWS:
        p.weighted_windows = g_value_get_boolean (value);
        break;
      case PROP_TIREDNESS:
        p.tiredness = g_value_get_boolean (value);
        break;
      case PROP_SEED:
        p.seed = g_value_get_uint (value);
        break;
      default:
        G_OBJECT_WARN_INVALID_PROPERTY_ID (object, id, pspec);
        break;
    }
  }
  gst_tracker_base_settings_changed (GST_TRACKER_BASE (self));
  TRACKER_OBJECT_UNLOCK (self);
}

static void
gst_swarmtrack_get_property (GObject * object, guint id, GValue * value, GParamSpec * pspec)
{
  GstSwarmtrack *self = GST_SWARMTRACK (object);
  const SwarmParams & p = self->params;

  TRACKER_OBJECT_LOCK (self);
  if (!swarmtrack::get_numeric (numeric, PROP_FIRST_NUMERIC, id, p, value)) {
    switch (id) {
      case PROP_SCENT: g_value_set_flags (value, p.scent); break;
      case PROP_INTENSITY: g_value_set_flags (value, p.intensity); break;
      case PROP_COMBINATION: g_value_set_enum (value, int (p.combination)); break;
      case PROP_WEIGHTS: g_value_set_enum (value, int (p.weighting)); break;
      case PROP_PREPROCESS: g_value_set_enum (value, int (p.preprocess)); break;
      case PROP_WEIGHTED_WINDOWS: g_value_set_boolean (value, p.weighted_windows); break;
      case PROP_TIREDNESS: g_value_set_boolean (value, p.tiredness); break;
      case PROP_SEED: g_value_set_uint (value, p.seed); break;
      default: G_OBJECT_WARN_INVALID_PROPERTY_ID (object, id, pspec); break;
    }
  }
  TRACKER_OBJECT_UNLOCK (self);
}

static void
gst_swarmtrack_init (GstSwarmtrack * self)
{
  new (&self->params) SwarmParams ();
}

static void
gst_swarmtrack_finalize (GObject * object)
{
  GST_SWARMTRACK (object)->params.~SwarmParams ();
  G_OBJECT_CLASS (gst_swarmtrack_parent_class)->finalize (object);
}

static void
gst_swarmtrack_class_init (GstSwarmtrackClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstTrackerBaseClass *base_class = GST_TRACKER_BASE_CLASS (klass);
  const SwarmParams d;
  const GParamFlags rw = GParamFlags (G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
      GST_PARAM_MUTABLE_PLAYING);

  GST_DEBUG_CATEGORY_INIT (gst_swarmtrack_debug, "swarmtrack", 0, "swarmtrack element");
  gobject_class->set_property = gst_swarmtrack_set_property;
  gobject_class->get_property = gst_swarmtrack_get_property;
  gobject_class->finalize = gst_swarmtrack_finalize;
  base_class->create_tracker = create;
  base_class->configure_tracker = configure;

  swarmtrack::install_numeric (gobject_class, numeric, PROP_FIRST_NUMERIC, d, rw);
  g_object_class_install_property (gobject_class, PROP_SCENT,
      g_param_spec_flags ("scent", "Scent", "Features that make a prey's scent",
          scent_flags_get_type (), d.scent, rw));
  g_object_class_install_property (gobject_class, PROP_INTENSITY,
      g_param_spec_flags ("intensity", "Intensity", "Features that modulate the attraction",
          intensity_flags_get_type (), d.intensity, rw));
  g_object_class_install_property (gobject_class, PROP_COMBINATION,
      g_param_spec_enum ("combination", "Combination", "How intensities combine",
          combination_get_type (), int (d.combination), rw));
  g_object_class_install_property (gobject_class, PROP_WEIGHTS,
      g_param_spec_enum ("weights", "Weights", "How rule weights evolve",
          weighting_get_type (), int (d.weighting), rw));
  g_object_class_install_property (gobject_class, PROP_PREPROCESS,
      g_param_spec_enum ("preprocess", "Preprocess", "Noise filter applied around the swarm",
          preprocess_get_type (), int (d.preprocess), rw));
  g_object_class_install_property (gobject_class, PROP_WEIGHTED_WINDOWS,
      g_param_spec_boolean ("weighted-windows", "Weighted windows",
          "Preys far from the window centre count less (penalises jumps)",
          d.weighted_windows, rw));
  g_object_class_install_property (gobject_class, PROP_TIREDNESS,
      g_param_spec_boolean ("tiredness", "Tiredness",
          "Particles tire after long jumps and lead less until they recover", d.tiredness, rw));
  g_object_class_install_property (gobject_class, PROP_SEED,
      g_param_spec_uint ("seed", "Seed", "Seed of the random generators (runs are reproducible)",
          0, G_MAXUINT, d.seed, rw));

  gst_element_class_set_static_metadata (GST_ELEMENT_CLASS (klass),
      "Swarm tracker", "Filter/Analyzer/Video",
      "Tracks an object with a swarm of predator particles (boids) that hunt its colours and "
      "textures; attaches ROI and particle metadata and can draw the track",
      "swarmtrack developers");
  gst_type_mark_as_plugin_api (scent_flags_get_type (), GstPluginAPIFlags (0));
  gst_type_mark_as_plugin_api (intensity_flags_get_type (), GstPluginAPIFlags (0));
  gst_type_mark_as_plugin_api (combination_get_type (), GstPluginAPIFlags (0));
  gst_type_mark_as_plugin_api (weighting_get_type (), GstPluginAPIFlags (0));
  gst_type_mark_as_plugin_api (preprocess_get_type (), GstPluginAPIFlags (0));
}
