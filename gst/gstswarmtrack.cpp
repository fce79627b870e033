/**
 * SECTION:element-swarmtrack
 * @title: swarmtrack
 *
 * Tracks objects with a swarm of predator particles (boids, thesis chapter 4) that hunt the
 * pixels whose scent (colour, LBP texture, gradient, Laplacian) matches what each particle
 * remembers of the first frame, steered by hunt, cohesion, alignment and separation. The
 * target is the comfort-weighted centroid of the swarm.
 *
 * Each buffer carries, per track, a GstVideoRegionOfInterestMeta (roi_type "swarmtrack", id =
 * the track id, with a "tracking" param: confidence, lost, centre, velocity, dispersion) and
 * a GstSwarmtrackParticleMeta with the particles. Lost, found and ended tracks post element
 * messages ("swarmtrack-lost", "swarmtrack-found", "swarmtrack-ended").
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 filesrc location=clip.webm ! decodebin ! videoconvert ! \
 *     swarmtrack roi=120,80,40,40 ! videoconvert ! autovideosink
 * ]|
 */
#include "gstswarmtrack.h"

#include "base_types.h"
#include "element_template.h"
#include "swarmtrack/swarm_tracker.h"

using namespace swarmtrack;

static SWARMTRACK_DEFINE_GTYPE (scent_flags_get_type, flags, Flags, "GstSwarmtrackScent",
    {kScentColour, "RGB colour", "colour"},
    {kScentLbp, "Simplified LBP texture code", "lbp"},
    {kScentGradient, "Sobel gradient magnitude", "gradient"},
    {kScentLaplacian, "Laplacian zero crossings (gradient above 16)", "laplacian"})
static SWARMTRACK_DEFINE_GTYPE (intensity_flags_get_type, flags, Flags, "GstSwarmtrackIntensity",
    {kIntensityGradient, "Gradient magnitude", "gradient"},
    {kIntensityInvertedGradient, "1 - gradient magnitude", "inverted-gradient"},
    {kIntensityMotion, "1 + frame difference", "motion"},
    {kIntensitySalient, "Halved away from KLT points", "salient"},
    {kIntensityPheromone, "1 + pheromone concentration", "pheromone"})
static SWARMTRACK_DEFINE_GTYPE (combination_get_type, enum, Enum, "GstSwarmtrackCombination",
    {int (IntensityCombination::Product), "Product of intensities (4.11)", "product"},
    {int (IntensityCombination::Average), "Mean of intensities (4.12)", "average"})
static SWARMTRACK_DEFINE_GTYPE (weighting_get_type, enum, Enum, "GstSwarmtrackWeighting",
    {int (Weighting::Static), "The rule weights as set", "static"},
    {int (Weighting::NoiseWave),
        "Per particle and rule, a smooth random wave with the set weight as mean", "noise-wave"})
static SWARMTRACK_DEFINE_GTYPE (preprocess_get_type, enum, Enum, "GstSwarmtrackPreprocess",
    {int (Preprocess::None), "None", "none"},
    {int (Preprocess::Gaussian), "Gaussian blur as wide as the window", "gaussian"},
    {int (Preprocess::Median), "5x5 median", "median"},
    {int (Preprocess::Bilateral), "5x5 bilateral (range 64)", "bilateral"})

namespace {

const Property < SwarmParams > kProperties[] = {
  {PropertyKind::Int, "particles", "Particles",
      "About how many particles make the swarm", 1, 20000, nullptr,
      SWARMTRACK_FIELD (SwarmParams, particles)},
  {PropertyKind::OddInt, "window", "Window",
      "Side n of each particle's hunting window, pixels (odd); 0: three quarters of the "
      "first box's mean side, 11 to 61 (the thesis used 11)", 0, 101, nullptr,
      SWARMTRACK_FIELD (SwarmParams, window)},
  {PropertyKind::Int, "scent-list-size", "Scent list size",
      "Scents each particle remembers", 1, 16, nullptr,
      SWARMTRACK_FIELD (SwarmParams, scent_list_size)},
  {PropertyKind::Int, "pyramid-levels", "Pyramid levels",
      "Uncomfortable particles search up to 2^levels wider windows (0 = off)", 0,
      SwarmParams::kMostPyramidLevels, nullptr,
      SWARMTRACK_FIELD (SwarmParams, pyramid_levels)},
  {PropertyKind::Double, "delta", "Delta",
      "Scent bandwidth on the RGB scale: lower is more selective", 0.1, 255, nullptr,
      SWARMTRACK_FIELD (SwarmParams, delta)},
  {PropertyKind::Double, "salient-radius", "Salient radius",
      "Salient point neighbourhood lambda, pixels", 0.5, 50, nullptr,
      SWARMTRACK_FIELD (SwarmParams, salient_radius)},
  {PropertyKind::Double, "momentum", "Momentum",
      "w0: fraction of the previous velocity kept", 0, 1, nullptr,
      SWARMTRACK_FIELD (SwarmParams, momentum)},
  {PropertyKind::Double, "hunt", "Hunt weight",
      "w1: pull towards the preys", 0, 10, nullptr,
      SWARMTRACK_FIELD (SwarmParams, hunt)},
  {PropertyKind::Double, "cohesion", "Cohesion weight",
      "w2: pull towards the flockmates' weighted centre", 0, 10, nullptr,
      SWARMTRACK_FIELD (SwarmParams, cohesion)},
  {PropertyKind::Double, "alignment", "Alignment weight",
      "w3: follow the flockmates' weighted velocity", 0, 10, nullptr,
      SWARMTRACK_FIELD (SwarmParams, alignment)},
  {PropertyKind::Double, "separation", "Separation weight",
      "w4: push away from flockmates closer than n/2", 0, 10, nullptr,
      SWARMTRACK_FIELD (SwarmParams, separation)},
  {PropertyKind::Double, "exploration", "Exploration",
      "Random steps of up to this many half-windows for particles without comfort (0 = off)", 0, 10, nullptr,
      SWARMTRACK_FIELD (SwarmParams, exploration)},
  {PropertyKind::Double, "evaporation", "Evaporation",
      "Fraction of the pheromones that evaporates each frame", 0, 1, nullptr,
      SWARMTRACK_FIELD (SwarmParams, evaporation)},
  {PropertyKind::Double, "min-objectness", "Minimum objectness",
      "A particle whose prey colour is not this object-like (P(object | colour) against the "
      "ring around the first box) hunts the most object-like colour of its window instead; 0 "
      "keeps every prey", 0, 1, nullptr,
      SWARMTRACK_FIELD (SwarmParams, min_objectness)},
  {PropertyKind::Boolean, "hold-look", "Hold on the first look",
      "Each frame, move the swarm to the place near its box where the target's first look "
      "answers best, wherever it answers with a correlation of at least 0.4, and every 4 "
      "frames size the box (5% larger or smaller) as the look answers best, where it answers "
      "at least 0.6: the swarm's centre wanders over the object, and it has no sense of "
      "size; false keeps the box the size it was given", 0, 0, nullptr,
      SWARMTRACK_FIELD (SwarmParams, hold_look)},
  {PropertyKind::Double, "wave-min-step", "Noise wave minimum step",
      "Noise-wave weights: the slowest change per frame (1/longest section)", 0.001, 1, nullptr,
      SWARMTRACK_FIELD (SwarmParams, wave_min_step)},
  {PropertyKind::Double, "wave-max-step", "Noise wave maximum step",
      "Noise-wave weights: the fastest change per frame (1/shortest section)", 0.001, 1, nullptr,
      SWARMTRACK_FIELD (SwarmParams, wave_max_step)},
  {PropertyKind::Flags, "scent", "Scent", "Features that make a prey's scent", 0, 0,
      scent_flags_get_type, SWARMTRACK_FIELD (SwarmParams, scent)},
  {PropertyKind::Flags, "intensity", "Intensity", "Features that modulate the attraction", 0, 0,
      intensity_flags_get_type, SWARMTRACK_FIELD (SwarmParams, intensity)},
  {PropertyKind::Enum, "combination", "Combination", "How intensities combine", 0, 0,
      combination_get_type, SWARMTRACK_FIELD (SwarmParams, combination)},
  {PropertyKind::Enum, "weights", "Weights", "How rule weights evolve", 0, 0,
      weighting_get_type, SWARMTRACK_FIELD (SwarmParams, weighting)},
  {PropertyKind::Enum, "preprocess", "Preprocess", "Noise filter applied around the swarm", 0,
      0, preprocess_get_type, SWARMTRACK_FIELD (SwarmParams, preprocess)},
  {PropertyKind::Boolean, "weighted-windows", "Weighted windows",
      "Preys far from the window centre count less (penalises jumps)", 0, 0, nullptr,
      SWARMTRACK_FIELD (SwarmParams, weighted_windows)},
  {PropertyKind::Boolean, "tiredness", "Tiredness",
      "Particles tire after long jumps and lead less until they recover", 0, 0, nullptr,
      SWARMTRACK_FIELD (SwarmParams, tiredness)},
  {PropertyKind::UInt, "seed", "Seed", "Seed of the random generators (runs are reproducible)",
      0, G_MAXUINT, nullptr, SWARMTRACK_FIELD (SwarmParams, seed)},
};

std::string
check (SwarmParams & p)
{
  if (p.scent)
    return "";
  p.scent = kScentColour;
  return "scent is empty, which leaves the particles nothing to hunt: colour is used.";
}

/* Every particle hunts its window (side n; 0: from the box, 47 for a 64-pixel one): cost
 * grows with particles times n^2. Measured with swarmtrack-bench at 320x240, 64-pixel target:
 * 0.08 ms a frame at the defaults, 6.1 with 2000 particles, 21 with 2000 and n = 101, 60 with
 * 20000, 173 with 20000 and n = 101: about 1.2 ns per particle and window pixel. */
double
frameMs (const SwarmParams & p)
{
  const double n = p.window > 0 ? p.window : 47.0;
  return 0.08 + 1.2e-6 * p.particles * n * n;
}

const ElementInfo < SwarmParams > kInfo = {
  "swarmtrack", "GstSwarmtrack", "Swarm tracker",
  "Tracks objects with a swarm of predator particles (boids) that hunt their colours and "
      "textures; attaches ROI and particle metadata and can draw the tracks",
  gst_swarmtrack_draw_flags_get_type,
  0.4,  // higher flags too many frames on the target (uav_person11)
  {scent_flags_get_type, intensity_flags_get_type, combination_get_type, weighting_get_type,
      preprocess_get_type},
  check,
  frameMs,
};

}  // namespace

SWARMTRACK_TRACKER_ELEMENT (swarmtrack, SwarmTracker, SwarmParams, kInfo, kProperties);
