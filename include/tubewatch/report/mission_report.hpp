#pragma once
// From a mission (mission/mission.hpp: the paper's section V-A loop) to the
// report's plain data: the 3-D viewer with every plan and replan, the flown (true)
// trajectory and the mission's events (plans, replans, alarms, model failures,
// hold, land, goal) on its timeline, and the flight figures.
#include <string>

#include "tubewatch/mission/mission.hpp"
#include "tubewatch/report/html_report.hpp"

namespace tubewatch {

/// `period_s`: the control period (one truth point per loop, the first at t = 0).
ReportInput report_from_mission(const MissionResult& result, const Scene& scene, double period_s,
                                const std::string& model_name);

}  // namespace tubewatch
