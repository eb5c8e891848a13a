// opencv_seg.cpp - benchmark peer (not part of the product): times OpenCV
// 4.6 ximgproc SLIC and graph segmentation (Felzenszwalb) single-threaded on
// one photo and scores the result with wholetone's own metrics (metrics.h),
// so both sides are measured by the same definition.
//
//   opencv_seg IMAGE --method slic|fh [--region 10] [--ruler 10] [--iters 10]
//              [--min-element 25] [--slic-input lab|lab8|bgr] [--sigma 0.5] [--k 300]
//              [--min 20] [--reps 5]
//              [--gt A.png,B.png]
//   opencv_seg --resize IN OUT WIDTH HEIGHT      (area-resampled PNG copy)
//
// SLIC runs on the photo converted to CIELAB as floats (L 0..100, the scale
// of Achanta's code and of ours; --slic-input lab8: OpenCV's 8-bit Lab,
// bgr: the raw 8-bit BGR photo), includes the conversion in its time, then
// iterate(iters) and enforceLabelConnectivity(min-element). Graph
// segmentation runs processImage on the 8-bit BGR photo. Prints one JSON
// object: ms (median of reps), cpuMs (median process CPU time), msAll, regions (distinct OpenCV
// labels), regions4 (after splitting into 4-connected pieces), peakRssKb, boundaryRecall, ue, asa.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/segmentation.hpp>
#include <opencv2/ximgproc/slic.hpp>
#include <set>
#include <string>
#include <vector>

#include "wholetone/core/image_io.h"
#include "wholetone/segment/metrics.h"
#include "wholetone/segment/segment.h"

namespace {

double now() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start < s.size()) {
    size_t c = s.find(',', start);
    if (c == std::string::npos) c = s.size();
    if (c > start) out.push_back(s.substr(start, c - start));
    start = c + 1;
  }
  return out;
}

int fail(const std::string& m) {
  std::fprintf(stderr, "opencv_seg: %s\n", m.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(0);
  std::vector<std::string> a(argv + 1, argv + argc);
  if (a.size() == 5 && a[0] == "--resize") {
    cv::Mat img = cv::imread(a[1], cv::IMREAD_COLOR);
    if (img.empty()) return fail("cannot read " + a[1]);
    cv::Mat out;
    cv::resize(img, out, cv::Size(std::atoi(a[3].c_str()), std::atoi(a[4].c_str())), 0, 0,
               cv::INTER_AREA);
    return cv::imwrite(a[2], out) ? 0 : fail("cannot write " + a[2]);
  }
  if (a.empty()) return fail("usage: opencv_seg IMAGE --method slic|fh [options]");
  std::map<std::string, std::string> opt;
  for (size_t i = 1; i + 1 < a.size(); i += 2) opt[a[i].substr(2)] = a[i + 1];
  auto num = [&](const char* k, double d) { return opt.count(k) ? std::atof(opt[k].c_str()) : d; };
  const std::string method = opt.count("method") ? opt["method"] : "slic";
  const int reps = std::max(1, int(num("reps", 5)));
  cv::Mat bgr = cv::imread(a[0], cv::IMREAD_COLOR);
  if (bgr.empty()) return fail("cannot read " + a[0]);

  cv::Mat labels;
  std::vector<double> times, cpuTimes;
  for (int r = 0; r < reps; ++r) {
    const double t0 = now();
    const std::clock_t c0 = std::clock();
    if (method == "slic") {
      cv::Mat f, lab;
      const std::string input = opt.count("slic-input") ? opt["slic-input"] : "lab";
      if (input == "bgr") {
        lab = bgr;
      } else if (input == "lab8") {
        cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
      } else {
        bgr.convertTo(f, CV_32F, 1.0 / 255.0);
        cv::cvtColor(f, lab, cv::COLOR_BGR2Lab);
      }
      auto slic = cv::ximgproc::createSuperpixelSLIC(
          lab, cv::ximgproc::SLIC, int(num("region", 10)), float(num("ruler", 10)));
      slic->iterate(int(num("iters", 10)));
      slic->enforceLabelConnectivity(int(num("min-element", 25)));
      slic->getLabels(labels);
    } else if (method == "fh") {
      auto gs = cv::ximgproc::segmentation::createGraphSegmentation(
          num("sigma", 0.5), float(num("k", 300)), int(num("min", 20)));
      gs->processImage(bgr, labels);
    } else {
      return fail("unknown method " + method);
    }
    times.push_back(now() - t0);
    cpuTimes.push_back(1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC);
  }
  std::sort(cpuTimes.begin(), cpuTimes.end());
  struct rusage ru;  // peak memory of decoding + segmenting (before scoring)
  getrusage(RUSAGE_SELF, &ru);
  const long peakKb = ru.ru_maxrss;
  std::vector<double> sorted = times;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];

  wt::LabelImage li;
  li.width = labels.cols;
  li.height = labels.rows;
  li.labels.resize(li.size());
  std::set<int> distinct;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const int v = labels.at<int>(y, x);
      li.labels[size_t(y) * size_t(li.width) + size_t(x)] = v;
      distinct.insert(v);
    }
  wt::relabelConnected(li);  // ids dense for the metrics; boundaries unchanged

  std::string evalJson;
  if (opt.count("gt")) {
    std::vector<wt::IntImage> gts;
    for (const auto& g : splitList(opt["gt"])) {
      auto bytes = wt::readFileBytes(g);
      if (!bytes) return fail(bytes.status().message());
      auto gi = wt::decodeIntImage(bytes.value().data(), bytes.value().size());
      if (!gi) return fail(g + ": " + gi.status().message());
      gts.push_back(gi.take());
    }
    auto m = wt::evaluateSegmentation(li, nullptr, gts, 2.0);
    if (!m) return fail(m.status().message());
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  ",\"boundaryRecall\":%.6f,\"undersegmentationError\":%.6f,"
                  "\"achievableSegmentationAccuracy\":%.6f,\"compactness\":%.6f",
                  m.value().boundaryRecall, m.value().undersegmentationError,
                  m.value().achievableSegmentationAccuracy, m.value().compactness);
    evalJson = buf;
  }
  std::string all;
  for (double t : times) all += (all.empty() ? "" : ",") + std::to_string(t);
  std::printf(
      "{\"method\":\"%s\",\"width\":%d,\"height\":%d,\"ms\":%.3f,\"cpuMs\":%.3f,\"msAll\":[%s],"
      "\"regions\":%zu,\"regions4\":%d,\"peakRssKb\":%ld%s}\n",
      method.c_str(), li.width, li.height, median, cpuTimes[cpuTimes.size() / 2], all.c_str(),
      distinct.size(), li.numRegions, peakKb, evalJson.c_str());
  return 0;
}
