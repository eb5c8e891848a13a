// schedule.cpp - the annealing schedule of Xu & Kaplan 2008, section 6, the
// default algorithm's additions and the linearised C_area (see
// threshold/schedule.h).
#include "wholetone/threshold/schedule.h"

#include <algorithm>
#include <cmath>

#include "wholetone/core/detmath.h"

namespace wt {

namespace {

constexpr double kColdRatio = 1e-4;  // work bound: the nominal schedule ends at T0 x this
constexpr double kSlopeStep = 2.0;   // multiplier change per sweep per unit of area error

}  // namespace

double nominalSweeps(const AnnealOptions& o) {
  return std::ceil(det::log(kColdRatio) / det::log(o.cooling)) + double(o.patience);
}

double temperatureScale(TemperatureUnit unit, const Energy& e) {
  double scale = 1.0;
  switch (unit) {
    case TemperatureUnit::Typical: scale = e.typicalDelta() / 100.0; break;
    case TemperatureUnit::Regions: scale = 1.0 / double(e.graph().numRegions); break;
    case TemperatureUnit::Energy: scale = 1.0; break;
  }
  if (!(scale > 0)) scale = 1e-12;
  return scale;
}

// Section 4: "We initialize the b_i randomly" (the annealer), then section 6
// from T0.
void AnnealSchedule::start(const AnnealOptions& o, int numRegions, int64_t visits) {
  algorithm_ = o.algorithm;
  numRegions_ = numRegions;
  cursor_ = 0;
  temperature_ = o.initialTemperature;
  sinceBest_ = 0;
  uphill_ = 0;
  runStartVisits_ = visits;
  plan(o);
}

// The work bound of the default algorithm (ours, see schedule.h): when N x
// the schedule's nominal length would exceed the annealing share of
// max-visits, the schedule is compressed by f = share / (N x nominal):
// cooling^(1/f) per sweep and patience x f, so the run still goes from T0
// to T0 / 10^4 (hot to cold) within the bound.
void AnnealSchedule::plan(const AnnealOptions& o) {
  cooling_ = o.cooling;
  patience_ = o.patience;
  maxVisits_ = o.maxVisits;
  annealBudget_ = 0;
  if (o.algorithm != AnnealAlgorithm::Default || o.maxVisits <= 0) return;
  annealBudget_ = o.maxVisits - o.maxVisits / 4;
  const double nominal = nominalSweeps(o);
  const double work = nominal * double(numRegions_);
  if (work <= double(annealBudget_)) return;
  const double f = double(annealBudget_) / work;
  cooling_ = det::pow(o.cooling, 1.0 / f);
  patience_ = std::max(1, int(double(o.patience) * f + 0.5));
}

bool AnnealSchedule::afterSweep(int64_t visits) {
  temperature_ *= cooling_;
  ++sinceBest_;
  // Default algorithm: the best must survive `patience` *cold* steps; while
  // more than 5% of the visits of a sweep still accept an uphill move the
  // system is hot and the count restarts (ours: with T0 = 100 the paper's
  // rule can stop while the best survives hot steps).
  if (algorithm_ == AnnealAlgorithm::Default && uphill_ * 20 > int64_t(numRegions_)) sinceBest_ = 0;
  uphill_ = 0;
  // Default algorithm: the work bound ends the annealing.
  const bool bound = annealBudget_ > 0 && visits - runStartVisits_ >= annealBudget_;
  return sinceBest_ >= patience_ || bound;
}

// Section 6: "each adjustment causes a small increase in annealing temperature".
void AnnealSchedule::reheat(double amount, int64_t visits, bool newSweep) {
  temperature_ += amount;
  sinceBest_ = 0;
  runStartVisits_ = visits;  // a live change gets a fresh work bound
  if (newSweep) cursor_ = 0;
}

void AreaMultiplier::start(int run) {
  strategy_ = run % 3;
  until_ = strategy_ == 0 ? 30.0 : 0.0;
  slope_ = 0;
}

void AreaMultiplier::update(Energy& e, bool annealing, double temperature) {
  linear_ = annealing && e.areaWeight() > 0 && strategy_ != 1 && temperature >= until_;
  if (!linear_) slope_ = 0;
  e.setAreaSlope(linear_, slope_);
}

void AreaMultiplier::afterSweep(Energy& e, double temperature) {
  if (linear_ && temperature < until_) {
    linear_ = false;
    e.setAreaSlope(false, 0);
  }
  if (linear_) {
    // Dual ascent on the multiplier of S = T_area.
    const double err = double(e.blackArea()) / double(e.graph().totalArea()) - e.targetArea();
    slope_ = std::min(1.0, std::max(-1.0, slope_ + kSlopeStep * err));
    e.setAreaSlope(true, slope_);
  }
}

void AreaMultiplier::stop(Energy& e) {
  linear_ = false;
  e.setAreaSlope(false, 0);
}

}  // namespace wt
