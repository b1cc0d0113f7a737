// libhedcut-optflow.so: the yardstick's flows of another family than the warm start's DIS
// (DeepFlow, Weinzaepfel et al. 2013; TV-L1, Zach et al. 2007), from OpenCV's contrib
// optflow module. A module of its own, loaded by `hedcut metrics` at first use
// (src/motion/contrib_flow.cpp): the contrib library links some 150 others, whose loading
// every run of hedcut would otherwise pay for, stills included.
#include <opencv2/optflow.hpp>

#include <cstdio>
#include <exception>

namespace {

cv::Ptr<cv::DenseOpticalFlow> make(int method) {
  if (method == 0) return cv::optflow::createOptFlow_DeepFlow();
  if (method == 1) return cv::optflow::DualTVL1OpticalFlow::create();
  return {};
}

}  // namespace

// The flow u with from(x) ~ to(x + u), both 8-bit gray of one size, into `flow` (CV_32FC2).
// method: 0 DeepFlow, 1 TV-L1. Returns 0, or writes the reason into `why` and returns 1.
extern "C" int hedcut_optflow_calc(int method, const cv::Mat* from, const cv::Mat* to, cv::Mat* flow, char* why,
                                   size_t whyLen) {
  try {
    // One instance a method and a thread: both keep buffers between calls.
    thread_local cv::Ptr<cv::DenseOpticalFlow> algos[2];
    if (method < 0 || method > 1) throw std::invalid_argument("unknown method");
    if (!algos[method]) algos[method] = make(method);
    algos[method]->calc(*from, *to, *flow);
    return 0;
  } catch (const std::exception& e) {
    std::snprintf(why, whyLen, "%s", e.what());
    return 1;
  }
}
