// blur.h - separable Gaussian blur of float planes.
//
// Kernel: g(x) = exp(-x^2 / (2 sigma^2)) sampled at integers |x| <= ceil(3 sigma),
// normalised to sum 1. Borders clamp to the edge pixel. sigma <= 0 copies.
// O(W*H*radius) time, one W*H scratch plane. Deterministic (no FMA: the
// build uses -ffp-contract=off).
#pragma once

#include <vector>

#include "wholetone/core/image.h"

namespace wt {

std::vector<float> gaussianKernel(double sigma);
// Blur `channels` interleaved float channels of a width x height image.
void gaussianBlur(const float* src, float* dst, int width, int height, int channels, double sigma);
LabImage gaussianBlur(const LabImage& img, double sigma);

}  // namespace wt
