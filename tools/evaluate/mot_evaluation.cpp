#include "mot_evaluation.h"

#include <glib.h>

#include <cstdio>
#include <map>

#include "mot_sequence.h"
#include "runner.h"

namespace swarmtrack::eval {

namespace {

struct Row {
  std::string sequence, tracker;
  MotScore score;
  double idf1 = 0.0;  // the score's, or pooled: the mean over the sequences
  double ms = 0.0;
};

void row(const std::string& seq, const std::string& tracker, const MotScore& s, double ms) {
  printf("%-16s %-44s %7.3f %6.3f %6ld %6ld %5ld %8.3f\n", seq.c_str(), tracker.substr(0, 44).c_str(),
         s.mota(), s.idf1(), s.false_positives, s.misses, s.switches, ms);
  fflush(stdout);
}

// For tools/report.py: every row, per sequence and pooled, with the detections' settings.
bool writeJson(const std::string& path, int every, double min_score, const std::vector<Row>& rows) {
  FILE* f = fopen(path.c_str(), "w");
  if (!f) return false;
  fprintf(f, "{\"det_every\": %d, \"min_score\": %g, \"rows\": [", every, min_score);
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    fprintf(f, "%s\n {\"sequence\": %s, \"tracker\": %s, \"mota\": %.6f, "
            "\"idf1\": %.6f, \"fp\": %ld, \"misses\": %ld, \"switches\": %ld, "
            "\"truth\": %ld, \"ms_per_frame\": %.4f}", i ? "," : "", jsonString(r.sequence).c_str(),
            jsonString(r.tracker).c_str(),
            r.score.mota(), r.idf1, r.score.false_positives, r.score.misses, r.score.switches,
            r.score.truth, r.ms);
  }
  fprintf(f, "\n]}\n");
  return fclose(f) == 0;
}

// A tracker's label as a folder name: letters, digits, '-' and '.' kept, the rest '_'.
std::string folderName(size_t index, const std::string& label) {
  std::string name = std::to_string(index) + "-" + label;
  for (char& c : name)
    if (!g_ascii_isalnum(c) && c != '-' && c != '.') c = '_';
  return name;
}

// MOTChallenge's result format: frame,id,x,y,w,h,conf,-1,-1,-1 (frames and pixels from 1).
bool writeResults(const std::string& path, const std::vector<MotBox>& tracks) {
  FILE* f = fopen(path.c_str(), "w");
  if (!f) return false;
  for (const MotBox& b : tracks)
    fprintf(f, "%d,%d,%.2f,%.2f,%.2f,%.2f,%.4f,-1,-1,-1\n", b.frame, b.id, b.box.x + 1,
            b.box.y + 1, b.box.width, b.box.height, b.confidence);
  return fclose(f) == 0;
}

}  // namespace

int runMotEvaluation(const std::string& root, const std::vector<std::string>& elements,
                     int every, double min_score, const std::string& sequences,
                     const std::string& json, const std::string& results) {
  std::vector<Row> rows;
  std::vector<std::string> dirs = motSequenceDirs(root);
  if (!sequences.empty()) {
    std::vector<std::string> picked;
    gchar** names = g_strsplit(sequences.c_str(), ",", -1);
    for (gchar** n = names; *n; ++n) picked.push_back(root + "/" + *n);
    g_strfreev(names);
    dirs = picked;
  }
  if (dirs.empty()) {
    g_printerr("no MOTChallenge sequences (folders with seqinfo.ini) in %s\n", root.c_str());
    return 2;
  }
  std::vector<std::string> labels = {"SORT", "IOU tracker"};
  for (const std::string& e : elements) labels.push_back(e + " roi-from=det");
  std::map<std::string, MotScore> pooled;
  std::map<std::string, std::vector<double>> idf1s;
  if (every == 1)
    printf("detections: score >= %g, on every frame\n", min_score);
  else
    printf("detections: score >= %g, on frames 1, %d, %d, ...\n", min_score, 1 + every,
           1 + 2 * every);
  printf("%-16s %-44s %7s %6s %6s %6s %5s %8s\n", "sequence", "tracker", "MOTA", "IDF1", "FP",
         "misses", "IDsw", "ms/frame");
  for (const std::string& dir : dirs) {
    MotSequence s;
    std::string why;
    if (!loadMotSequence(dir, &s, &why)) {
      g_printerr("%s\n", why.c_str());
      return 2;
    }
    const MotInput in = motInput(s, min_score, every);
    for (size_t k = 0; k < labels.size(); ++k) {
      const std::string& label = labels[k];
      double ms = 0.0;
      std::vector<MotBox> tracks;
      if (label == "SORT") {
        tracks = runSort(in);
      } else if (label == "IOU tracker") {
        tracks = runIouTracker(in);
      } else {
        tracks = runElementOnMot(s, in, label, &ms, &why);
        if (!why.empty()) {
          g_printerr("%s on %s: %s\n", label.c_str(), s.name.c_str(), why.c_str());
          return 1;
        }
      }
      if (!results.empty()) {
        const std::string folder = results + "/" + folderName(k, label);
        if (g_mkdir_with_parents(folder.c_str(), 0755) != 0 ||
            !writeResults(folder + "/" + s.name + ".txt", tracks)) {
          g_printerr("cannot write the results into %s\n", folder.c_str());
          return 1;
        }
      }
      const MotScore score = scoreMot(s.truth, tracks);
      row(s.name, label, score, ms);
      rows.push_back({s.name, label, score, score.idf1(), ms});
      pooled[label] += score;
      idf1s[label].push_back(score.idf1());
    }
  }
  printf("%-16s %-44s %7s %6s %6s %6s %5s\n", "pooled", "tracker", "MOTA", "mIDF1", "FP",
         "misses", "IDsw");
  for (const std::string& label : labels) {
    double mean = 0.0;
    for (double v : idf1s[label]) mean += v / double(idf1s[label].size());
    const MotScore& p = pooled[label];
    printf("%-16s %-44s %7.3f %6.3f %6ld %6ld %5ld\n", "pooled", label.substr(0, 44).c_str(),
           p.mota(), mean, p.false_positives, p.misses, p.switches);
    rows.push_back({"pooled", label, p, mean, 0.0});
  }
  if (!json.empty() && !writeJson(json, every, min_score, rows)) {
    g_printerr("cannot write %s\n", json.c_str());
    return 1;
  }
  return 0;
}

}  // namespace swarmtrack::eval
