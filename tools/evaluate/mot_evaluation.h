// swarmtrack-evaluate --mot: SORT, the IOU tracker and element lines on the MOTChallenge
// sequences of a folder, on the same public detections; a table per sequence and pooled.
#pragma once

#include <string>
#include <vector>

namespace swarmtrack::eval {

// `elements`: element lines, each run with roi-from=det added; `json`, if not empty, gets
// every row; `results`, if not empty, is a folder that gets every tracker's boxes in
// MOTChallenge's result format, one folder per tracker (`results`/<k>-<tracker>/<seq>.txt, k
// its place in the table), as the benchmark's own tools read them. Returns the exit code.
int runMotEvaluation(const std::string& root, const std::vector<std::string>& elements,
                     int every, double min_score, const std::string& sequences,
                     const std::string& json = {}, const std::string& results = {});

}  // namespace swarmtrack::eval
