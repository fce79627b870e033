#include "roi_parse.h"

#include <cmath>
#include <glib.h>

namespace swarmtrack {

bool parseRoi(const char* text, cv::Rect2d* box) {
  if (!text) return false;
  gchar** parts = g_strsplit(text, ",", -1);
  double v[4];
  bool ok = g_strv_length(parts) == 4;
  for (int i = 0; ok && i < 4; ++i) {
    gchar* field = g_strstrip(parts[i]);
    gchar* end = nullptr;
    v[i] = g_ascii_strtod(field, &end);
    ok = end != field && *end == '\0' && std::isfinite(v[i]) && std::fabs(v[i]) < 1e7;
  }
  g_strfreev(parts);
  if (!ok || v[2] <= 0.0 || v[3] <= 0.0) return false;
  *box = cv::Rect2d(v[0], v[1], v[2], v[3]);
  return true;
}

bool parseRois(const char* text, std::vector<cv::Rect2d>* boxes) {
  if (!text) return false;
  gchar** parts = g_strsplit(text, ";", -1);
  std::vector<cv::Rect2d> out;
  bool ok = parts[0] != nullptr;
  for (gchar** p = parts; ok && *p; ++p) {
    cv::Rect2d b;
    ok = parseRoi(*p, &b);
    out.push_back(b);
  }
  g_strfreev(parts);
  if (ok) *boxes = std::move(out);
  return ok;
}

}  // namespace swarmtrack
