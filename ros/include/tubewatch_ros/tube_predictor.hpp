#pragma once
// TubePredictor: the small interface through which the ROS node asks, at every
// pose, for the tube of the next horizon and its verdicts. The online monitor of
// issue 6 (sliding horizon, closed loop, faults) is meant to replace the simple
// implementation below by implementing this interface; the node does not change.
#include <memory>

#include "tubewatch/geometry/vec3.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/monitoring/obstacle_sets.hpp"
#include "tubewatch/models/uncertain_model.hpp"
#include "tubewatch/scene/scene.hpp"

namespace tubewatch::rosbridge {

struct PredictionRequest {
  double t = 0.0;        ///< time of the measurement, s (the scene's epoch for moving obstacles)
  Vec3 position;         ///< measured position, m
  Vec3 command;          ///< the command applied from now on (driver units)
  Vec3 waypoint;         ///< the way point currently steered to
  int waypoint_index = 0;
};

class TubePredictor {
 public:
  virtual ~TubePredictor() = default;
  /// The tube from the measurement over the predictor's horizon, with its
  /// collision, arena and reach verdicts filled in (MonitoredTube from monitor.hpp).
  virtual MonitoredTube predict(const PredictionRequest& request) = 0;
};

struct HeldCommandSettings {
  double horizon_s = 1.0;       ///< > 0, s
  double step_s = 0.0105;       ///< integration step, s (> 0; the authors' sample period)
  double sensor_box_m = 0.002;  ///< half-width of the measurement box, m (>= 0)
  double inflation_m = -1.0;    ///< obstacle inflation, m; < 0: the scene's
  double reach_margin_m = 0.2;  ///< way point margin box half-width, m (> 0)

  /// Throws SettingError naming the field.
  void validate() const;
};

/// The paper's open-loop semantics from one measurement: the box measurement
/// +- sensor_box, then the current command HELD over the whole horizon, stepped
/// with the monitor's OpenLoopPropagator (each step an enclosure, outward-rounded; see
/// models/velocity_contractor.hpp for the proof). The tube encloses every trajectory of the
/// model under that held command; it does not know that a controller will change
/// the command later (that is what the closed-loop / online monitor adds). For a
/// lag model the initial velocity is only known to be within +-v_max.
class HeldCommandPredictor final : public TubePredictor {
 public:
  /// Validates the model and the settings (SettingError).
  HeldCommandPredictor(UncertainModel model, const Scene& scene, HeldCommandSettings settings);
  MonitoredTube predict(const PredictionRequest& request) override;

 private:
  UncertainModel model_;
  ObstacleSets obstacles_;
  HeldCommandSettings settings_;
};

}  // namespace tubewatch::rosbridge
