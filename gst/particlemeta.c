#include "gst/swarmtrack/particlemeta.h"

#include <gst/video/video.h>
#include <math.h>
#include <string.h>

GType
gst_swarmtrack_particle_meta_api_get_type (void)
{
  static GType type = 0;
  /* Positions depend on the frame's geometry: dropped or rescaled like ROI metas. */
  static const gchar *tags[] = { GST_META_TAG_VIDEO_STR,
    GST_META_TAG_VIDEO_SIZE_STR, GST_META_TAG_VIDEO_ORIENTATION_STR, NULL };

  if (g_once_init_enter (&type)) {
    GType t = gst_meta_api_type_register ("GstSwarmtrackParticleMetaAPI", tags);
    g_once_init_leave (&type, t);
  }
  return type;
}

static gboolean
particle_meta_init (GstMeta * meta, gpointer params, GstBuffer * buffer)
{
  GstSwarmtrackParticleMeta *m = (GstSwarmtrackParticleMeta *) meta;
  (void) params;
  (void) buffer;
  m->track_id = 0;
  memset (&m->estimate, 0, sizeof m->estimate);
  m->x = m->y = m->width = m->height = 0.0;
  m->n_particles = 0;
  m->particles = NULL;
  m->n_links = 0;
  m->links = NULL;
  return TRUE;
}

static void
particle_meta_free (GstMeta * meta, GstBuffer * buffer)
{
  GstSwarmtrackParticleMeta *m = (GstSwarmtrackParticleMeta *) meta;
  (void) buffer;
  g_free (m->particles);
  g_free (m->links);
  m->particles = NULL;
  m->links = NULL;
}

static gboolean
particle_meta_transform (GstBuffer * dest, GstMeta * meta, GstBuffer * buffer,
    GQuark type, gpointer data)
{
  GstSwarmtrackParticleMeta *src = (GstSwarmtrackParticleMeta *) meta;
  GstSwarmtrackParticleMeta *dst;
  (void) buffer;

  if (GST_META_TRANSFORM_IS_COPY (type)) {
    dst = gst_buffer_add_swarmtrack_particle_meta (dest, src->track_id,
        src->n_particles, src->n_links);
    if (!dst)
      return FALSE;
    dst->estimate = src->estimate;
    dst->x = src->x;
    dst->y = src->y;
    dst->width = src->width;
    dst->height = src->height;
    memcpy (dst->particles, src->particles,
        src->n_particles * sizeof (GstSwarmtrackParticle));
    memcpy (dst->links, src->links, src->n_links * sizeof (GstSwarmtrackLink));
    return TRUE;
  }
  if (GST_VIDEO_META_TRANSFORM_IS_SCALE (type)) {
    GstVideoMetaTransform *trans = data;
    gdouble sx = (gdouble) GST_VIDEO_INFO_WIDTH (trans->out_info) /
        GST_VIDEO_INFO_WIDTH (trans->in_info);
    gdouble sy = (gdouble) GST_VIDEO_INFO_HEIGHT (trans->out_info) /
        GST_VIDEO_INFO_HEIGHT (trans->in_info);
    guint i;

    dst = gst_buffer_add_swarmtrack_particle_meta (dest, src->track_id,
        src->n_particles, src->n_links);
    if (!dst)
      return FALSE;
    dst->estimate = src->estimate;
    dst->estimate.centre_x *= sx;
    dst->estimate.centre_y *= sy;
    dst->estimate.velocity_x *= sx;
    dst->estimate.velocity_y *= sy;
    dst->estimate.dispersion *= sqrt (sx * sy);
    dst->x = src->x * sx;
    dst->y = src->y * sy;
    dst->width = src->width * sx;
    dst->height = src->height * sy;
    for (i = 0; i < src->n_particles; i++) {
      dst->particles[i] = src->particles[i];
      dst->particles[i].x = (gfloat) (src->particles[i].x * sx);
      dst->particles[i].y = (gfloat) (src->particles[i].y * sy);
    }
    /* Rest lengths change with the geometry; strains do not (for uniform scaling). */
    for (i = 0; i < src->n_links; i++) {
      dst->links[i] = src->links[i];
      dst->links[i].rest = (gfloat) (src->links[i].rest * sqrt (sx * sy));
    }
    return TRUE;
  }
  return FALSE;                 /* other transforms invalidate positions */
}

const GstMetaInfo *
gst_swarmtrack_particle_meta_get_info (void)
{
  static const GstMetaInfo *info = NULL;

  if (g_once_init_enter ((GstMetaInfo **) & info)) {
    const GstMetaInfo *mi =
        gst_meta_register (GST_SWARMTRACK_PARTICLE_META_API_TYPE,
        "GstSwarmtrackParticleMeta", sizeof (GstSwarmtrackParticleMeta),
        particle_meta_init, particle_meta_free, particle_meta_transform);
    g_once_init_leave ((GstMetaInfo **) & info, (GstMetaInfo *) mi);
  }
  return info;
}

GstSwarmtrackParticleMeta *
gst_buffer_add_swarmtrack_particle_meta (GstBuffer * buffer, guint track_id,
    guint n_particles, guint n_links)
{
  GstSwarmtrackParticleMeta *m;

  g_return_val_if_fail (GST_IS_BUFFER (buffer), NULL);
  m = (GstSwarmtrackParticleMeta *) gst_buffer_add_meta (buffer,
      GST_SWARMTRACK_PARTICLE_META_INFO, NULL);
  if (!m)
    return NULL;
  m->track_id = track_id;
  m->n_particles = n_particles;
  m->particles = g_new0 (GstSwarmtrackParticle, n_particles ? n_particles : 1);
  m->n_links = n_links;
  m->links = g_new0 (GstSwarmtrackLink, n_links ? n_links : 1);
  return m;
}

GstSwarmtrackParticleMeta *
gst_buffer_get_swarmtrack_particle_meta_id (GstBuffer * buffer, guint track_id)
{
  gpointer state = NULL;
  GstMeta *meta;

  g_return_val_if_fail (GST_IS_BUFFER (buffer), NULL);
  while ((meta = gst_buffer_iterate_meta_filtered (buffer, &state,
              GST_SWARMTRACK_PARTICLE_META_API_TYPE)))
    if (((GstSwarmtrackParticleMeta *) meta)->track_id == track_id)
      return (GstSwarmtrackParticleMeta *) meta;
  return NULL;
}

GList *
gst_buffer_get_swarmtrack_tracks (GstBuffer * buffer)
{
  gpointer state = NULL;
  GstMeta *meta;
  GList *tracks = NULL;

  g_return_val_if_fail (GST_IS_BUFFER (buffer), NULL);
  while ((meta = gst_buffer_iterate_meta_filtered (buffer, &state,
              GST_SWARMTRACK_PARTICLE_META_API_TYPE)))
    tracks = g_list_prepend (tracks, meta);
  return g_list_reverse (tracks);
}

GstSwarmtrackParticle *
gst_swarmtrack_particle_meta_get_particle (GstSwarmtrackParticleMeta * meta, guint index)
{
  g_return_val_if_fail (meta != NULL, NULL);
  return index < meta->n_particles ? &meta->particles[index] : NULL;
}

GstSwarmtrackLink *
gst_swarmtrack_particle_meta_get_link (GstSwarmtrackParticleMeta * meta, guint index)
{
  g_return_val_if_fail (meta != NULL, NULL);
  return index < meta->n_links ? &meta->links[index] : NULL;
}
