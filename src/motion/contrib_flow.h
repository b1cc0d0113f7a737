#pragma once
// The yardstick's flows from OpenCV's contrib optflow module (DeepFlow, TV-L1), through
// libhedcut-optflow.so, loaded at first use (src/yardstick/optflow_module.cpp says why).
#include <opencv2/core.hpp>

#include <stdexcept>
#include <string>

namespace hedcut::motion {

// The module is missing or failed to load, or the flow failed: the message says which.
class ContribFlowError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ContribFlow { DeepFlow = 0, TvL1 = 1 };

// The flow u with from(x) ~ to(x + u) (8-bit gray frames of one size), CV_32FC2.
void contribFlow(ContribFlow method, const cv::Mat& from, const cv::Mat& to, cv::Mat& flow);

// Whether the module can be loaded here (a test that needs it reports SKIP otherwise).
bool contribFlowAvailable(std::string* why = nullptr);

}  // namespace hedcut::motion
