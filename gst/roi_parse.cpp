#include "roi_parse.h"

#include <cmath>
#include <cstring>
#include <glib.h>

namespace swarmtrack {

namespace {

bool fail(std::string* why, std::string text) {
  if (why) *why = std::move(text);
  return false;
}

}  // namespace

std::string boxProblem(double x, double y, double w, double h) {
  static const char* const names[] = {"x", "y", "width", "height"};
  const double v[4] = {x, y, w, h};
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(v[i]) || std::fabs(v[i]) >= 1e7) {
      gchar buf[G_ASCII_DTOSTR_BUF_SIZE];
      return std::string(names[i]) + " " + g_ascii_formatd(buf, sizeof buf, "%g", v[i]) +
             (std::isfinite(v[i])
                  ? " is too large for a pixel position (10 million or more either way)"
                  : " is not a finite pixel position");
    }
  if (w <= 0.0 && h <= 0.0) return "its width and height are not positive";
  if (w <= 0.0) return "its width is not positive";
  if (h <= 0.0) return "its height is not positive";
  return "";
}

bool parseRoi(const char* text, cv::Rect2d* box, std::string* why) {
  if (!text) return fail(why, "no box");
  gchar** parts = g_strsplit(text, ",", -1);
  const guint n = g_strv_length(parts);
  double v[4];
  std::string problem;
  if (n != 4) {
    problem = "it has " + std::to_string(n) + (n == 1 ? " value" : " values") + ", not 4";
  } else {
    static const char* const names[] = {"x", "y", "width", "height"};
    for (int i = 0; problem.empty() && i < 4; ++i) {
      gchar* field = g_strstrip(parts[i]);
      gchar* end = nullptr;
      v[i] = g_ascii_strtod(field, &end);
      // Decimal only: strtod also reads hexadecimal ("0x10" as 16), which no one means here.
      const bool hex = strpbrk(field, "xX") != nullptr;
      if (end == field || *end != '\0' || hex)
        problem = std::string(names[i]) + " \"" + field + "\" is not a number";
    }
    if (problem.empty()) problem = boxProblem(v[0], v[1], v[2], v[3]);
  }
  g_strfreev(parts);
  if (!problem.empty()) return fail(why, problem);
  *box = cv::Rect2d(v[0], v[1], v[2], v[3]);
  return true;
}

bool parseRois(const char* text, std::vector<cv::Rect2d>* boxes, std::string* why) {
  if (!text || !*text) return fail(why, "no box");
  gchar** parts = g_strsplit(text, ";", -1);
  std::vector<cv::Rect2d> out;
  std::string problem;
  for (gchar** p = parts; problem.empty() && *p; ++p) {
    cv::Rect2d b;
    // Name the box only when there are several.
    const bool several = g_strv_length(parts) > 1;
    const std::string place = several ? "box " + std::to_string(p - parts + 1) : "the box";
    if (!*g_strstrip(*p))
      problem = place + " is empty (a \";\" with no box after or before it)";
    else if (!parseRoi(*p, &b, &problem))
      problem = several ? place + " \"" + *p + "\": " + problem : problem;
    out.push_back(b);
  }
  g_strfreev(parts);
  if (!problem.empty()) return fail(why, problem);
  *boxes = std::move(out);
  return true;
}

}  // namespace swarmtrack
