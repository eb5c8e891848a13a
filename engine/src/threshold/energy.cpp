// energy.cpp - the terms of the artistic thresholding energy
// (Xu & Kaplan 2008, section 3) and their combination (section 3.5).
#include "wholetone/threshold/energy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "wholetone/core/detmath.h"

namespace wt {

namespace {

// d_ij^e, with 0^e = 0.
double contrastPow(double d, double e) { return d <= 0 ? 0.0 : det::pow(d, e); }

}  // namespace

Status validateWeights(const Weights& w) {
  const char* names[5] = {"w-col", "w-area", "w-alike", "w-opp", "w-group"};
  double v[5] = {w.col, w.area, w.alike, w.opp, w.group};
  double sum = 0;
  for (int t = 0; t < 5; ++t) {
    if (!std::isfinite(v[t]))
      return invalidArgument(std::string("weight ") + names[t] + " must be finite, not " +
                             formatNumber(v[t]));
    if (v[t] < 0)
      return invalidArgument(std::string("weight ") + names[t] + " = " + formatNumber(v[t]) +
                             " is negative; weights must be >= 0");
    sum += v[t];
  }
  if (!(sum > 0))
    return invalidArgument(
        "all weights (w-col, w-area, w-alike, w-opp, w-group) are zero; at least one must be "
        "positive");
  return Status::ok();
}

Status validateEnergyParams(const EnergyParams& e) {
  WT_RETURN_IF_ERROR(validateWeights(e.weights));
  if (!std::isfinite(e.targetArea) || e.targetArea < 0 || e.targetArea > 1)
    return invalidArgument("target-area = " + formatNumber(e.targetArea) + " is outside [0, 1]");
  if (!std::isfinite(e.exponent) || e.exponent <= 0 || e.exponent > 1)
    return invalidArgument("exponent = " + formatNumber(e.exponent) + " is outside (0, 1]");
  if (!std::isfinite(e.p) || e.p < 1)
    return invalidArgument("p = " + formatNumber(e.p) + " must be a finite number >= 1");
  return Status::ok();
}

Result<EnergyParams> energyParamsFrom(const ParamSet& params) {
  EnergyParams e;
  e.weights.col = params.get("w-col");
  e.weights.area = params.get("w-area");
  e.weights.alike = params.get("w-alike");
  e.weights.opp = params.get("w-opp");
  e.weights.group = params.get("w-group");
  e.targetArea = params.get("target-area");
  e.exponent = params.get("exponent");
  e.p = params.get("p");
  Status s = validateEnergyParams(e);
  if (!s) return s;
  return e;
}

// ---- 3.1 colour matching -----------------------------------------------------
void ColourTerm::init(const RegionGraph& g) {
  const size_t n = size_t(g.numRegions);
  dBlack_.resize(n);
  dWhite_.resize(n);
  gain_.resize(n);
  const Lab black{0, 0, 0}, white{100, 0, 0};
  const double inv = 1.0 / double(g.totalArea());
  for (size_t i = 0; i < n; ++i) {
    dBlack_[i] = colourDistance(g.lab[i], black);
    dWhite_[i] = colourDistance(g.lab[i], white);
    gain_[i] = double(g.area[i]) * (dBlack_[i] - dWhite_[i]) * inv;
  }
  sum_ = 0;
}

double ColourTerm::total(const RegionGraph& g, const Assignment& b) const {
  double s = 0;
  for (size_t i = 0; i < size_t(g.numRegions); ++i)
    s += double(g.area[i]) * (b[i] ? dBlack_[i] : dWhite_[i]);
  return s / double(g.totalArea());
}

// ---- 3.2 area matching -------------------------------------------------------
void AreaTerm::init(const RegionGraph& g, double targetArea) {
  totalArea_ = g.totalArea();
  invTotal_ = 1.0 / double(totalArea_);
  setTarget(targetArea);
  black_ = 0;
}

double AreaTerm::total(const RegionGraph& g, const Assignment& b) const {
  int64_t s = 0;
  for (size_t i = 0; i < size_t(g.numRegions); ++i)
    if (b[i]) s += g.area[i];
  return absDiff(s) * invTotal_;
}

void AreaTerm::reset(const RegionGraph& g, const Assignment& b) {
  black_ = 0;
  for (size_t i = 0; i < size_t(g.numRegions); ++i)
    if (b[i]) black_ += g.area[i];
}

// ---- 3.3 boundary contrast ---------------------------------------------------
void AlikeTerm::init(const RegionGraph& g, double exponent, double p) {
  coef_.resize(g.edges.size());
  double norm = 0;
  for (const auto& e : g.edges) norm += double(e.length) * (e.crossesFeature ? p : 1.0);
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const auto& e = g.edges[k];
    double pij = e.crossesFeature ? p : 1.0;
    coef_[k] = norm > 0 ? double(e.length) * contrastPow(e.d, exponent) * pij / norm : 0.0;
  }
  sum_ = 0;
}

double AlikeTerm::total(const RegionGraph& g, const Assignment& b) const {
  double s = 0;
  for (size_t k = 0; k < g.edges.size(); ++k)
    if (b[size_t(g.edges[k].a)] == b[size_t(g.edges[k].b)]) s += coef_[k];
  return s;
}

double AlikeTerm::delta(const RegionGraph& g, const Assignment& b, int i) const {
  double d = 0;
  const uint8_t bi = b[size_t(i)];
  for (int k = g.adjOffset[size_t(i)]; k < g.adjOffset[size_t(i) + 1]; ++k) {
    double c = coef_[size_t(g.adjEdge[size_t(k)])];
    d += b[size_t(g.adjNeighbour[size_t(k)])] == bi ? -c : c;
  }
  return d;
}

void OppTerm::init(const RegionGraph& g, double exponent) {
  coef_.resize(g.edges.size());
  double norm = 0;
  for (const auto& e : g.edges) norm += double(e.length);
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const auto& e = g.edges[k];
    coef_[k] = norm > 0 ? double(e.length) * (1.0 - contrastPow(e.d, exponent)) / norm : 0.0;
  }
  sum_ = 0;
}

double OppTerm::total(const RegionGraph& g, const Assignment& b) const {
  double s = 0;
  for (size_t k = 0; k < g.edges.size(); ++k)
    if (b[size_t(g.edges[k].a)] != b[size_t(g.edges[k].b)]) s += coef_[k];
  return s;
}

double OppTerm::delta(const RegionGraph& g, const Assignment& b, int i) const {
  double d = 0;
  const uint8_t bi = b[size_t(i)];
  for (int k = g.adjOffset[size_t(i)]; k < g.adjOffset[size_t(i) + 1]; ++k) {
    double c = coef_[size_t(g.adjEdge[size_t(k)])];
    d += b[size_t(g.adjNeighbour[size_t(k)])] == bi ? c : -c;
  }
  return d;
}

// ---- 3.4 feature homogeneity -------------------------------------------------
void GroupTerm::init(const RegionGraph& g) {
  black_.assign(size_t(g.numFeatures), 0);
  count_.assign(size_t(g.numFeatures), 0);
  for (size_t i = 0; i < size_t(g.numRegions); ++i)
    if (g.feature[i] >= 0) count_[size_t(g.feature[i])]++;
  invM_ = g.numFeatures > 0 ? 1.0 / double(g.numFeatures) : 0.0;
  sum_ = 0;
}

double GroupTerm::featureCost(int64_t u, int64_t n) const {
  if (n <= 0) return 0.0;
  int64_t diff = 2 * u - n;  // u - v with v = n - u
  if (diff < 0) diff = -diff;
  return (1.0 - double(diff) / double(n)) * invM_;
}

double GroupTerm::total(const RegionGraph& g, const Assignment& b) const {
  std::vector<int64_t> u(size_t(g.numFeatures), 0);
  for (size_t i = 0; i < size_t(g.numRegions); ++i)
    if (g.feature[i] >= 0 && b[i]) u[size_t(g.feature[i])]++;
  double s = 0;
  for (size_t k = 0; k < u.size(); ++k) s += featureCost(u[k], count_[k]);
  return s;
}

double GroupTerm::delta(const RegionGraph& g, const Assignment& b, int i) const {
  return deltaAs(g, i, b[size_t(i)]);
}

double GroupTerm::deltaAs(const RegionGraph& g, int i, uint8_t colour) const {
  int f = g.feature[size_t(i)];
  if (f < 0) return 0.0;
  int64_t u = black_[size_t(f)], n = count_[size_t(f)];
  int64_t u2 = u + (colour ? -1 : 1);
  return featureCost(u2, n) - featureCost(u, n);
}

void GroupTerm::commit(const RegionGraph& g, const Assignment& b, int i) {
  int f = g.feature[size_t(i)];
  if (f < 0) return;
  sum_ += delta(g, b, i);
  black_[size_t(f)] += b[size_t(i)] ? -1 : 1;
}

void GroupTerm::reset(const RegionGraph& g, const Assignment& b) {
  std::fill(black_.begin(), black_.end(), 0);
  for (size_t i = 0; i < size_t(g.numRegions); ++i)
    if (g.feature[i] >= 0 && b[i]) black_[size_t(g.feature[i])]++;
  sum_ = 0;
  for (size_t k = 0; k < black_.size(); ++k) sum_ += featureCost(black_[k], count_[k]);
}

// ---- 3.5 total cost ----------------------------------------------------------
Status Energy::init(const RegionGraph& g, const EnergyParams& params) {
  WT_RETURN_IF_ERROR(validateEnergyParams(params));
  if (g.numRegions <= 0 || g.area.size() != size_t(g.numRegions) ||
      g.adjOffset.size() != size_t(g.numRegions) + 1)
    return invalidArgument("energy: region graph is empty or malformed");
  g_ = &g;
  params_ = params;
  col_.init(g);
  area_.init(g, params.targetArea);
  alike_.init(g, params.exponent, params.p);
  opp_.init(g, params.exponent);
  group_.init(g);
  b_.assign(size_t(g.numRegions), 0);
  rebuildFused();
  return setAssignment(b_);
}

void Energy::rebuildFused() {
  const Weights& w = params_.weights;
  wSum_ = w.col + w.area + w.alike + w.opp + w.group;
  const double inv = 1.0 / wSum_;
  wArea_ = w.area * inv;
  invTotalArea_ = 1.0 / double(g_->totalArea());
  wGroup_ = w.group * inv;
  const size_t n = size_t(g_->numRegions);
  colGain_.resize(n);
  for (size_t i = 0; i < n; ++i) colGain_[i] = w.col * inv * col_.gain(int(i));
  adjGain_.resize(g_->adjEdge.size());
  for (size_t k = 0; k < adjGain_.size(); ++k) {
    int e = g_->adjEdge[k];
    adjGain_[k] = (w.opp * opp_.coef(e) - w.alike * alike_.coef(e)) * inv;
  }
  local_.resize(n);
  if (b_.size() == n) refreshLocal();
}

void Energy::refreshLocal() {
  const int n = g_->numRegions;
  for (int i = 0; i < n; ++i) local_[size_t(i)] = localFromScratch(i);
}

double Energy::localDrift() const {
  double worst = 0;
  for (int i = 0; i < g_->numRegions; ++i)
    worst = std::max(worst, std::fabs(local_[size_t(i)] - localFromScratch(i)));
  return worst;
}

Status Energy::setWeights(const Weights& w) {
  WT_RETURN_IF_ERROR(validateWeights(w));
  params_.weights = w;
  if (g_) rebuildFused();
  return Status::ok();
}

Status Energy::setContrast(double exponent, double p) {
  EnergyParams next = params_;
  next.exponent = exponent;
  next.p = p;
  WT_RETURN_IF_ERROR(validateEnergyParams(next));
  params_ = next;
  if (!g_) return Status::ok();
  alike_.init(*g_, exponent, p);
  opp_.init(*g_, exponent);
  rebuildFused();
  return setAssignment(b_);
}

Status Energy::setTargetArea(double t) {
  if (!std::isfinite(t) || t < 0 || t > 1)
    return invalidArgument("target-area = " + formatNumber(t) + " is outside [0, 1]");
  params_.targetArea = t;
  area_.setTarget(t);
  return Status::ok();
}

Status Energy::setAssignment(const Assignment& b) {
  if (!g_) return invalidArgument("energy: not initialised");
  if (b.size() != size_t(g_->numRegions))
    return invalidArgument("assignment has " + std::to_string(b.size()) + " values for " +
                           std::to_string(g_->numRegions) + " regions");
  for (size_t i = 0; i < b.size(); ++i)
    if (b[i] > 1)
      return invalidArgument("assignment value " + std::to_string(int(b[i])) + " at region " +
                             std::to_string(i) + " is not 0 or 1");
  if (&b != &b_) b_ = b;
  col_.reset(*g_, b_);
  area_.reset(*g_, b_);
  alike_.reset(*g_, b_);
  opp_.reset(*g_, b_);
  group_.reset(*g_, b_);
  refreshLocal();
  return Status::ok();
}

double Energy::value() const {
  const Weights& w = params_.weights;
  return (w.col * col_.value() + w.area * area_.value() + w.alike * alike_.value() +
          w.opp * opp_.value() + w.group * group_.value()) /
         wSum_;
}

double Energy::drift() const { return std::fabs(value() - fromScratch(b_).total); }

EnergyBreakdown Energy::breakdown() const {
  EnergyBreakdown e;
  e.col = col_.value();
  e.area = area_.value();
  e.alike = alike_.value();
  e.opp = opp_.value();
  e.group = group_.value();
  e.total = value();
  return e;
}

EnergyBreakdown Energy::fromScratch(const Assignment& b) const {
  EnergyBreakdown e;
  const Weights& w = params_.weights;
  e.col = col_.total(*g_, b);
  e.area = area_.total(*g_, b);
  e.alike = alike_.total(*g_, b);
  e.opp = opp_.total(*g_, b);
  e.group = group_.total(*g_, b);
  e.total =
      (w.col * e.col + w.area * e.area + w.alike * e.alike + w.opp * e.opp + w.group * e.group) /
      wSum_;
  return e;
}

double Energy::typicalDelta() const {
  const size_t n = size_t(g_->numRegions);
  std::vector<int64_t> featureSize(size_t(g_->numFeatures), 0);
  for (size_t i = 0; i < n; ++i)
    if (g_->feature[i] >= 0) featureSize[size_t(g_->feature[i])]++;
  double s = 0;
  const double invArea = 1.0 / double(g_->totalArea());
  for (size_t i = 0; i < n; ++i) {
    double d = std::fabs(colGain_[i]);
    for (int k = g_->adjOffset[i]; k < g_->adjOffset[i + 1]; ++k)
      d += std::fabs(adjGain_[size_t(k)]);
    d += wArea_ * double(g_->area[i]) * invArea;
    if (wGroup_ != 0 && g_->feature[i] >= 0)
      d += wGroup_ * 2.0 / double(featureSize[size_t(g_->feature[i])]) / double(g_->numFeatures);
    s += d;
  }
  return s / double(n);
}

}  // namespace wt
