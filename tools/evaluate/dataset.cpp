#include "dataset.h"

#include <glib.h>
#include <glib/gstdio.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace swarmtrack::eval {

bool parseGroundTruth(const std::string& text, std::vector<cv::Rect2d>* truth) {
  truth->clear();
  gchar** lines = g_strsplit(text.c_str(), "\n", -1);
  for (gchar** l = lines; *l; ++l) {
    gchar* line = g_strstrip(*l);
    if (!*line) continue;
    gchar** fields = g_strsplit_set(line, ", \t", -1);
    double v[4] = {NAN, NAN, NAN, NAN};
    int k = 0;
    for (gchar** f = fields; *f && k < 4; ++f) {
      if (!**f) continue;
      gchar* end = nullptr;
      v[k] = g_ascii_strtod(*f, &end);
      if (end == *f) v[k] = NAN;  // "NaN" parses; anything else unreadable is NaN too
      ++k;
    }
    g_strfreev(fields);
    truth->emplace_back(v[0] - 1, v[1] - 1, v[2], v[3]);
  }
  g_strfreev(lines);
  return !truth->empty();
}

bool loadSequence(const std::string& root, const std::string& name, Sequence* seq) {
  seq->name = name;
  seq->dir = root + "/" + name;
  gchar* text = nullptr;
  if (!g_file_get_contents((seq->dir + "/groundtruth_rect.txt").c_str(), &text, nullptr, nullptr))
    return false;
  const bool ok = parseGroundTruth(text, &seq->truth);
  g_free(text);
  return ok && !std::isnan(seq->truth[0].x);
}

std::vector<std::string> listSequences(const std::string& root) {
  std::vector<std::string> names;
  GDir* dir = g_dir_open(root.c_str(), 0, nullptr);
  if (!dir) return names;
  while (const gchar* n = g_dir_read_name(dir)) {
    gchar* gt = g_build_filename(root.c_str(), n, "groundtruth_rect.txt", nullptr);
    if (g_file_test(gt, G_FILE_TEST_EXISTS)) names.push_back(n);
    g_free(gt);
  }
  g_dir_close(dir);
  std::sort(names.begin(), names.end());
  return names;
}

Sequence scaledBy(const Sequence& seq, int factor) {
  Sequence out = seq;
  out.scale = seq.scale * factor;
  for (cv::Rect2d& b : out.truth)
    b = cv::Rect2d(b.x * factor, b.y * factor, b.width * factor, b.height * factor);
  return out;
}

bool everyKth(const Sequence& seq, int k, const std::string& folder, Sequence* out) {
  *out = seq;
  out->dir = folder + "/" + seq.name;
  out->first = 1;
  out->truth.clear();
  if (g_mkdir_with_parents((out->dir + "/img").c_str(), 0700) != 0) return false;
  for (size_t i = 0, n = 1; i < seq.truth.size(); i += size_t(k), ++n) {
    const std::string from = cv::format("%s/img/%04d.jpg", seq.dir.c_str(), seq.first + int(i));
    gchar* absolute = g_canonicalize_filename(from.c_str(), nullptr);
    const std::string link = cv::format("%s/img/%04zu.jpg", out->dir.c_str(), n);
    const bool made = symlink(absolute, link.c_str()) == 0;
    g_free(absolute);
    if (!made) return false;
    out->truth.push_back(seq.truth[i]);
  }
  return true;
}

void removeEveryKth(const std::vector<Sequence>& made, const std::string& folder) {
  for (const Sequence& s : made) {
    for (size_t n = 1; n <= s.truth.size(); ++n)
      g_remove(cv::format("%s/img/%04zu.jpg", s.dir.c_str(), n).c_str());
    g_rmdir((s.dir + "/img").c_str());
    g_rmdir(s.dir.c_str());
  }
  g_rmdir(folder.c_str());
}

Sequence startingAt(const Sequence& seq, size_t start) {
  Sequence out = seq;
  if (start == 0) return out;
  out.name = seq.name + "@" + std::to_string(seq.first + int(start));
  out.first = seq.first + int(start);
  out.truth.assign(seq.truth.begin() + long(start), seq.truth.end());
  return out;
}

}  // namespace swarmtrack::eval
