#include "swarmtrack/cpu_features.h"

#include <opencv2/core/utility.hpp>

namespace swarmtrack {

bool hasAvx2() {
  static const bool has = cv::checkHardwareSupport(CV_CPU_AVX2);
  return has;
}

}  // namespace swarmtrack
