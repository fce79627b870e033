/**
 * SECTION:element-ragdolltrack
 * @title: ragdolltrack
 *
 * Tracks objects with a sentient ragdoll (thesis chapter 5): particles joined by distance
 * constraints (Verlet integration, a relaxation solver), each following its patch by template
 * matching with a bank of views, context-based updating and a canonic view, around a root
 * particle that covers the whole object (an SSD template, or a correlation filter learnt
 * against the context with a scale filter). Layouts come from grids or salient points linked
 * by Delaunay edges.
 *
 * Each buffer carries, per track, a GstVideoRegionOfInterestMeta (roi_type "ragdolltrack",
 * id = the track id, with a "tracking" param: confidence, lost, centre, velocity,
 * dispersion) and a GstSwarmtrackParticleMeta with the particles, their masses and the links.
 * Lost, found and ended tracks post element messages ("ragdolltrack-lost", "-found",
 * "-ended").
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 filesrc location=clip.webm ! decodebin ! videoconvert ! \
 *     ragdolltrack roi=120,80,40,40 draw=box+ids+links ! videoconvert ! autovideosink
 * ]|
 */
#include "gstragdolltrack.h"

#include "base_types.h"
#include "element_template.h"
#include "swarmtrack/ragdoll_tracker.h"

using namespace swarmtrack;

static SWARMTRACK_DEFINE_GTYPE (layout_get_type, enum, Enum, "GstRagdolltrackLayout",
    {int (Layout::SimpleGrid), "Grid, 4 neighbours linked", "simple-grid"},
    {int (Layout::RigidGrid), "Grid, 8 neighbours linked", "rigid-grid"},
    {int (Layout::DelaunayGrid), "Grid, Delaunay links", "delaunay-grid"},
    {int (Layout::Klt), "KLT corners, Delaunay links", "klt"},
    {int (Layout::Salient),
        "Scale-space (SIFT) keypoints sized by their scale, Delaunay links", "salient"})
static SWARMTRACK_DEFINE_GTYPE (update_get_type, enum, Enum, "GstRagdolltrackUpdate",
    {int (UpdatePolicy::None), "Never update the views", "none"},
    {int (UpdatePolicy::Full), "Context-based updates, any view may go", "full"},
    {int (UpdatePolicy::Canonic),
        "Context-based updates, the first frame's view stays", "canonic"})
static SWARMTRACK_DEFINE_GTYPE (mass_get_type, enum, Enum, "GstRagdolltrackMass",
    {int (MassPolicy::Matching), "Match quality of the best view", "matching"},
    {int (MassPolicy::Utility), "Utility of the best view", "utility"},
    {int (MassPolicy::MatchingUtility), "Match quality x utility",
        "matching-utility"},
    {int (MassPolicy::WorstView), "Match quality of the worst view", "worst-view"},
    {int (MassPolicy::LinkStress), "Lighter when its links are stressed",
        "link-stress"},
    {int (MassPolicy::Uniform), "All the same", "uniform"})
static SWARMTRACK_DEFINE_GTYPE (visual_get_type, enum, Enum, "GstRagdolltrackVisual",
    {int (VisualProcess::Ssd), "SSD templates (thesis 5.4.2)", "ssd"},
    {int (VisualProcess::Correlation),
        "Correlation filter on gradient cells and colour, learnt against the context, with "
        "a scale filter (thesis 7.3)", "correlation"})

namespace {

const Property < RagdollParams > kProperties[] = {
  {PropertyKind::Int, "iterations", "Iterations",
      "Relaxation passes per frame: more is stiffer", 0, 100, nullptr,
      SWARMTRACK_FIELD (RagdollParams, iterations)},
  {PropertyKind::Int, "view-bank-size", "View bank size",
      "Views each particle remembers", 1, 16, nullptr,
      SWARMTRACK_FIELD (RagdollParams, bank_capacity)},
  {PropertyKind::OddInt, "template-size", "Template size",
      "Side every view is resampled to, pixels (odd)", 3, 63, nullptr,
      SWARMTRACK_FIELD (RagdollParams, template_size)},
  {PropertyKind::Int, "search-factor", "Search factor",
      "Search window side over template side", 1, 9, nullptr,
      SWARMTRACK_FIELD (RagdollParams, search_factor)},
  {PropertyKind::Double, "particle-size", "Particle size",
      "Particle side as a fraction of the box's smaller side (salient layouts use their "
      "scale)", 0.02, 1.0, nullptr,
      SWARMTRACK_FIELD (RagdollParams, layout_params.particle_fraction)},
  {PropertyKind::Double, "min-variance", "Minimum variance",
      "Patches with less colour variance are left out of the layout (with fewer than 3 salient "
      "or KLT points left, the layout is a Delaunay grid; a grid whose patches are all flatter "
      "keeps them all)", 0, 10000, nullptr,
      SWARMTRACK_FIELD (RagdollParams, layout_params.min_variance)},
  {PropertyKind::Int, "max-particles", "Maximum particles",
      "At most this many particles", 1, 5000, nullptr,
      SWARMTRACK_FIELD (RagdollParams, layout_params.max_particles)},
  {PropertyKind::Int, "distractors", "Distractors",
      "Look-alikes the root remembers (what came second to its match); it prefers places "
      "unlike them (0: it searches by likeness to its views alone)", 0, 16, nullptr,
      SWARMTRACK_FIELD (RagdollParams, distractors)},
  {PropertyKind::Double, "colour-weight", "Colour weight",
      "How much the root's choice of place weighs how object-like the colours there are "
      "beside its own answer: the correlation filter's (colours against the rest of its "
      "window, learnt as it goes) or the SSD templates' (against the ring around the first "
      "box) (0: the filter or the templates alone)", 0.0, 1.0, nullptr,
      SWARMTRACK_FIELD (RagdollParams, colour_weight)},
  {PropertyKind::Double, "partner-reach", "Partner reach",
      "How far apart (in box diagonals) the ragdoll and its partner swarm must be before the "
      "surer one moves the other onto its target; nearer, both are on the object (0: at any "
      "distance)", 0.0, 10.0, nullptr,
      SWARMTRACK_FIELD (RagdollParams, partner_reach)},
  {PropertyKind::Double, "drag", "Drag",
      "Share of its speed each particle loses per frame (Jakobsen's drag; 0: the thesis' "
      "plain Verlet step, which carries a wrong jump on as speed)", 0.0, 1.0, nullptr,
      SWARMTRACK_FIELD (RagdollParams, drag)},
  {PropertyKind::Double, "wait-below", "Wait below",
      "Below this confidence the ragdoll waits where it is (no motion, no learning) until the"
      " object is seen again; apart from the reported lost-threshold", 0.0, 1.0, nullptr,
      SWARMTRACK_FIELD (RagdollParams, wait_below)},
  {PropertyKind::Double, "root-trust", "Root trust",
      "A root whose first-frame view answers below this (against its first frames) stays "
      "where it was and leads nobody", 0.0, 1.0, nullptr,
      SWARMTRACK_FIELD (RagdollParams, root_trust)},
  {PropertyKind::Enum, "layout", "Layout", "Where particles go and how they are linked", 0, 0,
      layout_get_type, SWARMTRACK_FIELD (RagdollParams, layout)},
  {PropertyKind::Enum, "update", "Update", "How view banks take new views", 0, 0,
      update_get_type, SWARMTRACK_FIELD (RagdollParams, update)},
  {PropertyKind::Enum, "mass", "Mass", "What makes a particle heavy (it pulls the others)", 0, 0,
      mass_get_type, SWARMTRACK_FIELD (RagdollParams, mass)},
  {PropertyKind::Enum, "visual", "Visual process",
      "How the root sees: SSD templates, or a correlation filter that learns what sets the "
      "object apart from its context and follows its scale (the other particles keep their "
      "templates)", 0, 0, visual_get_type, SWARMTRACK_FIELD (RagdollParams, visual)},
  {PropertyKind::Boolean, "adapt-scale", "Adapt scale",
      "The ragdoll follows the object's scale: the correlation root's scale filter, or (with "
      "SSD) the links stretching or shrinking together", 0, 0, nullptr,
      SWARMTRACK_FIELD (RagdollParams, adapt_scale)},
  {PropertyKind::Boolean, "root", "Root particle",
      "A particle covering the whole object, linked to every other, searches first and its "
      "motion predicts where the others search", 0, 0, nullptr,
      SWARMTRACK_FIELD (RagdollParams, root)},
  {PropertyKind::Boolean, "partner-swarm", "Partner swarm",
      "A tracking swarm runs beside the ragdoll; when one of the two is clearly more "
      "confident, it moves the other onto its target", 0, 0, nullptr,
      SWARMTRACK_FIELD (RagdollParams, partner_swarm)},
};

/* Every particle matches its template (side T) at each place of its search window (side T
 * times the search factor F): T^2 (T (F - 1) + 1)^2 pixel differences. Measured with
 * swarmtrack-bench at 320x240, 64-pixel target: 1.0 ms a frame at the defaults (11, 3), 37 at
 * (63, 3), 579 at (63, 9), 10 at (31, 5): 1 ms plus 0.57 ns per difference. */
double
frameMs (const RagdollParams & p)
{
  const double t = p.template_size, window = t * (p.search_factor - 1) + 1;
  return 1.0 + 5.7e-7 * t * t * window * window;
}

const ElementInfo < RagdollParams > kInfo = {
  "ragdolltrack", "GstRagdolltrack", "Ragdoll tracker",
  "Tracks objects with a sentient ragdoll: template-matching particles held together by "
      "distance constraints; attaches ROI and particle (with links) metadata and can draw "
      "the tracks",
  gst_ragdolltrack_draw_flags_get_type,
  0.55,  // its confidence climbs back part way while still off the target
  {layout_get_type, update_get_type, mass_get_type, visual_get_type},
  nullptr,
  frameMs,
};

}  // namespace

SWARMTRACK_TRACKER_ELEMENT (ragdolltrack, RagdollTracker, RagdollParams, kInfo, kProperties);
