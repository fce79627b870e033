/* What both elements use to describe their properties: enum/flags GTypes from a value table,
 * and numeric properties described once in a table of (name, range, field). */
#pragma once

#include <glib-object.h>

#include "swarmtrack/tracker.h"

/* Defines `GType func (void)` registering a GEnum (kind = enum) or GFlags (kind = flags). */
#define SWARMTRACK_DEFINE_GTYPE(func, kind, Kind, name, ...) \
  static GType func (void) { \
    static GType type = 0; \
    static const G##Kind##Value values[] = { __VA_ARGS__, {0, NULL, NULL} }; \
    if (g_once_init_enter (&type)) { \
      GType t = g_##kind##_register_static (name, values); \
      g_once_init_leave (&type, t); \
    } \
    return type; \
  }

namespace swarmtrack {

template <class Params>
struct NumericProperty {
  const char *name, *nick, *blurb;
  double min, max;
  bool integer;
  double (*get) (const Params &);
  void (*set) (Params &, double);
};

/* The getter and setter of a field `f` of `P`, for a NumericProperty. */
#define SWARMTRACK_FIELD(P, f) \
  [](const P & p) { return double (p.f); }, [](P & p, double v) { p.f = decltype (p.f) (v); }

template <class Params>
GParamSpec *
numeric_spec (const NumericProperty < Params > &n, const Params & defaults, GParamFlags flags)
{
  const double d = n.get (defaults);
  return n.integer
      ? g_param_spec_int (n.name, n.nick, n.blurb, int (n.min), int (n.max), int (d), flags)
      : g_param_spec_double (n.name, n.nick, n.blurb, n.min, n.max, d, flags);
}

template <class Params>
void
numeric_set (const NumericProperty < Params > &n, Params & p, const GValue * value)
{
  n.set (p, n.integer ? double (g_value_get_int (value)) : g_value_get_double (value));
}

template <class Params>
void
numeric_get (const NumericProperty < Params > &n, const Params & p, GValue * value)
{
  if (n.integer)
    g_value_set_int (value, int (n.get (p)));
  else
    g_value_set_double (value, n.get (p));
}

/* A table of numeric properties installed with consecutive ids from `first`. */
template <class Params, size_t N>
void
install_numeric (GObjectClass * klass, const NumericProperty < Params > (&table)[N],
    guint first, const Params & defaults, GParamFlags flags)
{
  for (size_t i = 0; i < N; ++i)
    g_object_class_install_property (klass, first + guint (i),
        numeric_spec (table[i], defaults, flags));
}

/* set_property/get_property for the table's ids; FALSE for an id outside it. */
template <class Params, size_t N>
bool
set_numeric (const NumericProperty < Params > (&table)[N], guint first, guint id, Params & p,
    const GValue * value)
{
  if (id < first || id >= first + N)
    return false;
  numeric_set (table[id - first], p, value);
  return true;
}

template <class Params, size_t N>
bool
get_numeric (const NumericProperty < Params > (&table)[N], guint first, guint id,
    const Params & p, GValue * value)
{
  if (id < first || id >= first + N)
    return false;
  numeric_get (table[id - first], p, value);
  return true;
}

/* configure_tracker for a core tracker type with params()/setParams() and a needsReinit()
 * for its parameters: applies `wanted` in place, or asks for a rebuild. */
template <class Core, class Params>
gboolean
configure_core (Tracker * tracker, const Params & wanted)
{
  Core *core = static_cast < Core * >(tracker);
  if (needsReinit (core->params (), wanted))
    return FALSE;
  core->setParams (wanted);
  return TRUE;
}

}  // namespace swarmtrack
