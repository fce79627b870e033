/* An element's properties described once, as a table of (kind, name, range or type, field of
 * the core's parameters): the table installs the GParamSpecs and does set/get. */
#pragma once

#include <glib-object.h>
#include <string>
#include <type_traits>

/* Defines `GType func (void)` registering a GEnum (kind = enum) or GFlags (kind = flags). */
#define SWARMTRACK_DEFINE_GTYPE(func, kind, Kind, name, ...) \
  GType func (void) { \
    static GType type = 0; \
    static const G##Kind##Value values[] = { __VA_ARGS__, {0, NULL, NULL} }; \
    if (g_once_init_enter (&type)) { \
      GType t = g_##kind##_register_static (name, values); \
      g_once_init_leave (&type, t); \
    } \
    return type; \
  }

/* The getter and setter of a field `f` of `P`, through a double (which holds every int,
 * unsigned, enum and flags value exactly). */
#define SWARMTRACK_FIELD(P, f) \
  [](const P & p) { return swarmtrack::to_double (p.f); }, \
  [](P & p, double v) { p.f = swarmtrack::from_double < decltype (p.f) > (v); }

namespace swarmtrack {

template <class T>
double
to_double (T v)
{
  if constexpr (std::is_enum_v < T >)
    return double (int (v));
  else
    return double (v);
}

template <class T>
T
from_double (double v)
{
  if constexpr (std::is_enum_v < T >)
    return T (int (v));
  else
    return T (v);
}

enum class PropertyKind { Int, OddInt, UInt, Double, Boolean, Enum, Flags };

template <class Params>
struct Property {
  PropertyKind kind;
  const char *name, *nick, *blurb;
  double min, max;              // Int, OddInt, UInt, Double
  GType (*type) (void);         // Enum, Flags
  double (*get) (const Params &);
  void (*set) (Params &, double);
};

template <class Params>
GParamSpec *
property_spec (const Property < Params > &p, const Params & defaults, GParamFlags flags)
{
  const double d = p.get (defaults);
  switch (p.kind) {
    case PropertyKind::Int:
    case PropertyKind::OddInt:
      return g_param_spec_int (p.name, p.nick, p.blurb, int (p.min), int (p.max), int (d), flags);
    case PropertyKind::UInt:
      return g_param_spec_uint (p.name, p.nick, p.blurb, guint (p.min), guint (p.max), guint (d),
          flags);
    case PropertyKind::Double:
      return g_param_spec_double (p.name, p.nick, p.blurb, p.min, p.max, d, flags);
    case PropertyKind::Boolean:
      return g_param_spec_boolean (p.name, p.nick, p.blurb, d != 0, flags);
    case PropertyKind::Enum:
      return g_param_spec_enum (p.name, p.nick, p.blurb, p.type (), int (d), flags);
    case PropertyKind::Flags:
      return g_param_spec_flags (p.name, p.nick, p.blurb, p.type (), guint (d), flags);
  }
  return nullptr;
}

/* Sets the field from `value`. An even value of an OddInt property is rounded up to the next
 * odd one (within its range), and `warning` then says so; 0, where the range allows it, is
 * kept (it means "automatic"). */
template <class Params>
void
property_set (const Property < Params > &p, Params & params, const GValue * value,
    std::string * warning)
{
  switch (p.kind) {
    case PropertyKind::Int:
      p.set (params, g_value_get_int (value));
      break;
    case PropertyKind::OddInt: {
      int v = g_value_get_int (value);
      if (v % 2 == 0 && v != 0) {  // 0 may mean "automatic" (within the range)
        const int odd = v + 1 <= int (p.max) ? v + 1 : v - 1;
        *warning = std::string (p.name) + " must be odd (the patch needs a centre pixel): " +
            std::to_string (v) + " is used as " + std::to_string (odd) + ".";
        v = odd;
      }
      p.set (params, v);
      break;
    }
    case PropertyKind::UInt:
      p.set (params, g_value_get_uint (value));
      break;
    case PropertyKind::Double:
      p.set (params, g_value_get_double (value));
      break;
    case PropertyKind::Boolean:
      p.set (params, g_value_get_boolean (value));
      break;
    case PropertyKind::Enum:
      p.set (params, g_value_get_enum (value));
      break;
    case PropertyKind::Flags:
      p.set (params, g_value_get_flags (value));
      break;
  }
}

template <class Params>
void
property_get (const Property < Params > &p, const Params & params, GValue * value)
{
  const double v = p.get (params);
  switch (p.kind) {
    case PropertyKind::Int:
    case PropertyKind::OddInt: g_value_set_int (value, int (v)); break;
    case PropertyKind::UInt: g_value_set_uint (value, guint (v)); break;
    case PropertyKind::Double: g_value_set_double (value, v); break;
    case PropertyKind::Boolean: g_value_set_boolean (value, v != 0); break;
    case PropertyKind::Enum: g_value_set_enum (value, int (v)); break;
    case PropertyKind::Flags: g_value_set_flags (value, guint (v)); break;
  }
}

}  // namespace swarmtrack
