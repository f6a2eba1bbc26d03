#include "config/prescription_reader.h"

#include <optional>

namespace vt::config {
namespace {

// A fraction that may be zero ("no step") and a fraction that must not be (a bound or factor).
const Range kFraction = Range::Closed(0, 1);
const Range kPositiveFraction = Range::OpenClosed(0, 1);
// A distance threshold on the demonstration's scale: above zero, at most an arm's span.
const Range kDistanceM = Range::OpenClosed(0, 1);

void ReadAmplitude(TableReader& t, motion::AmplitudeAdaptationSettings* out) {
  t.Bool("enabled", &out->enabled);
  t.Number("compliance_m", kDistanceM, &out->compliance_m);
  t.Number("min_fraction", kPositiveFraction, &out->min_fraction);
  t.Number("max_step_down", kFraction, &out->max_step_down);
  t.Number("step_up", kFraction, &out->step_up);
}

void ReadHold(TableReader& t, motion::HoldAdaptationSettings* out) {
  t.Bool("enabled", &out->enabled);
  t.Number("threshold_m", kDistanceM, &out->threshold_m);
  t.Number("shorten_factor", kPositiveFraction, &out->shorten_factor);
  t.Number("min_fraction", kFraction, &out->min_fraction);
  t.Number("step_up", kFraction, &out->step_up);
}

void ReadSpeed(TableReader& t, motion::SpeedAdaptationSettings* out) {
  t.Bool("enabled", &out->enabled);
  t.Number("threshold_m", kDistanceM, &out->threshold_m);
  t.Number("step_down", kFraction, &out->step_down);
  t.Number("min_fraction", kPositiveFraction, &out->min_fraction);
  t.Number("step_up", kFraction, &out->step_up);
}

void ReadWait(TableReader& t, motion::WaitAdaptationSettings* out) {
  t.Bool("enabled", &out->enabled);
  t.Number("good_performance", kFraction, &out->good_performance);
  t.Number("poor_performance", kFraction, &out->poor_performance);
  t.Number("step_s", Range::Closed(0, 60), &out->step_s);
  t.Number("min_s", Range::Closed(0, 600), &out->min_s);
  t.Number("max_s", Range::Closed(0, 600), &out->max_s);
  // The policy moves between the two thresholds and within the bounds; crossed ones leave it
  // no consistent rule, so they are errors (at the second key, or the first when only it is set).
  if (out->poor_performance > out->good_performance) {
    const char* key = t.Has("poor_performance") ? "poor_performance" : "good_performance";
    t.Fail(key, "poor_performance " + FormatNumber(out->poor_performance) +
                    " is above good_performance " + FormatNumber(out->good_performance));
  }
  if (out->min_s > out->max_s) {
    const char* key = t.Has("min_s") ? "min_s" : "max_s";
    t.Fail(key,
           "min_s " + FormatNumber(out->min_s) + " is above max_s " + FormatNumber(out->max_s));
  }
}

template <typename Settings>
void ReadStrategy(TableReader& adaptation, std::string_view key,
                  void (*read)(TableReader&, Settings*), Settings* out) {
  std::optional<TableReader> table = adaptation.Table(key);
  if (!table) return;
  read(*table, out);
  table->Finish();
}

}  // namespace

void ReadPrescription(TableReader& t, motion::Prescription* out) {
  t.Number("amplitude", Range::OpenClosed(0, 1), &out->amplitude);
  t.Number("hold_s", Range::Closed(0, 60), &out->hold_s);
  t.Number("wait_s", Range::Closed(0, 300), &out->wait_s);
  t.Number("speed", Range::Closed(0.1, 3), &out->speed);
  t.Integer("repetitions", 1, 100, &out->repetitions);
}

void ReadCompliance(TableReader& t, motion::ComplianceSettings* out) {
  t.Number("reaction_time_s", Range::Closed(0, 5), &out->reaction_time_s);
  t.Number("hold_tolerance_m", kDistanceM, &out->hold_tolerance_m);
  t.Number("constraint_tolerance_m", kDistanceM, &out->constraint_tolerance_m);
  t.Number("constraint_min_duration_s", Range::Closed(0, 10), &out->constraint_min_duration_s);
  t.Number("score_distance_m", Range::OpenClosed(0, 2), &out->score_distance_m);
  t.Bool("mirror", &out->mirror);
}

void ReadAdaptation(TableReader& t, motion::AdaptationSettings* out) {
  ReadStrategy(t, "amplitude", &ReadAmplitude, &out->amplitude);
  ReadStrategy(t, "hold", &ReadHold, &out->hold);
  ReadStrategy(t, "speed", &ReadSpeed, &out->speed);
  ReadStrategy(t, "wait", &ReadWait, &out->wait);
}

}  // namespace vt::config
