// swarmtrack-evaluate --mot: SORT, the IOU tracker and element lines on the MOTChallenge
// sequences of a folder, on the same public detections; a table per sequence and pooled.
#pragma once

#include <string>
#include <vector>

namespace swarmtrack::eval {

// `elements`: element lines, each run with roi-from=det added; `json`, if not empty, gets
// every row. Returns the exit code.
int runMotEvaluation(const std::string& root, const std::vector<std::string>& elements,
                     int every, double min_score, const std::string& sequences,
                     const std::string& json = {});

}  // namespace swarmtrack::eval
